// The panel's widgets over the Controls, its graph and log, drawn with Dear ImGui.
#include "app/window/panel.h"

#include <algorithm>
#include <cfloat>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <numbers>
#include <optional>
#include <stdexcept>
#include <string_view>
#include <type_traits>
#include <utility>

#include <backends/imgui_impl_glfw.h>
#include <imgui.h>
#include <imgui_internal.h>

#include "app/window/window_view.h"

namespace halfway::app {
namespace {

// A TrueType font reads better than ImGui's built-in 13-pixel bitmap font at 720 lines; Debian's
// fonts-dejavu-core installs this one. Without it the built-in font is used.
constexpr const char* kFont = "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf";
constexpr float kFontPixels = 15;
constexpr std::size_t kLogLines = 200;

template <typename E> struct Choices {
    std::vector<E> values;
    std::vector<std::string> labels; // NUL-terminated for ImGui
};

template <typename E> const Choices<E>& choicesOf() {
    static const Choices<E> choices = [] {
        Choices<E> c;
        // From the setting's table (scene/settings.h): a value added there appears here.
        for (const auto& row : scene::setting<E>().choices) {
            c.values.push_back(row.value);
            c.labels.emplace_back(row.name);
        }
        return c;
    }();
    return choices;
}

// A combo box over a setting's choices; true with `chosen` set when the user picked another.
// A setting that may be left unset (the map decode: each map's own) shows `unset` then.
template <typename E>
bool combo(const char* label, std::type_identity_t<std::optional<E>> current, E& chosen,
           const char* unset = "?") {
    const Choices<E>& c = choicesOf<E>();
    const auto at =
        current ? std::find(c.values.begin(), c.values.end(), *current) : c.values.end();
    const char* shown =
        at == c.values.end() ? unset : c.labels[std::size_t(at - c.values.begin())].c_str();
    bool changed = false;
    if (ImGui::BeginCombo(label, shown)) {
        for (std::size_t i = 0; i < c.values.size(); ++i) {
            const bool selected = current == c.values[i];
            if (ImGui::Selectable(c.labels[i].c_str(), selected) && !selected) {
                chosen = c.values[i];
                changed = true;
            }
            if (selected) ImGui::SetItemDefaultFocus();
        }
        ImGui::EndCombo();
    }
    return changed;
}

} // namespace

Panel::Panel(GLFWwindow* window, bool visible, bool scripted)
    : visible_(visible), scripted_(scripted) {
    IMGUI_CHECKVERSION();
    ImGui::CreateContext();
    ImGuiIO& io = ImGui::GetIO();
    io.IniFilename = nullptr; // no imgui.ini in the working folder: the layout is fixed
    io.LogFilename = nullptr;
    ImGui::StyleColorsDark();
    ImGuiStyle& style = ImGui::GetStyle();
    style.WindowRounding = 0;
    style.WindowBorderSize = 0;
    // Opaque: the overlay copies the panel's windows into the frame rather than blending them.
    style.Colors[ImGuiCol_WindowBg].w = 1;
    style.Colors[ImGuiCol_PopupBg].w = 1;
    std::error_code error;
    if (std::filesystem::exists(kFont, error))
        io.Fonts->AddFontFromFileTTF(kFont, kFontPixels);
    else
        io.Fonts->AddFontDefault();
    io.Fonts->Build(); // the overlay uploads it once it knows the target's format
    if (!ImGui_ImplGlfw_InitForVulkan(window, true)) {
        ImGui::DestroyContext();
        throw std::runtime_error("panel: ImGui's GLFW backend did not start");
    }
}

Panel::~Panel() {
    ImGui_ImplGlfw_Shutdown(); // puts the window's own callbacks back
    ImGui::DestroyContext();
}

bool Panel::wantsKeyboard() const {
    return visible_ && ImGui::GetIO().WantCaptureKeyboard;
}

bool Panel::wantsMouse() const {
    return visible_ && ImGui::GetIO().WantCaptureMouse;
}

void Panel::frameTime(double ms, const std::optional<render::PassTimes>& gpu) {
    frameMs_[std::size_t(graphNext_)] = float(ms);
    graphNext_ = (graphNext_ + 1) % kGraphFrames;
    graphCount_ = std::min(graphCount_ + 1, kGraphFrames);
    if (!gpu) return;
    const auto at = std::size_t(gpuNext_);
    gpuMs_.scene[at] = float(gpu->scene);
    gpuMs_.gamma[at] = float(gpu->gamma.value_or(0));
    gpuMs_.total[at] = float(gpu->total);
    gpuMs_.hasGamma[at] = gpu->gamma.has_value();
    gpuNext_ = (gpuNext_ + 1) % kGraphFrames;
    gpuCount_ = std::min(gpuCount_ + 1, kGraphFrames);
}

void Panel::log(int frame, std::string line) {
    char number[16];
    std::snprintf(number, sizeof number, "%5d  ", frame);
    log_.push_back(number + std::move(line));
    if (log_.size() > kLogLines) log_.pop_front();
    logGrew_ = true;
}

// The specular lobe of the probed pixel's first light, in polar form over the angle a between
// R and V: Phong's max(cos a, 0)^e, which ends at 90 degrees, and Blinn-Phong's N.H^e with
// N.H = cos(a/2) (the near-normal case the 4x rule comes from), which goes on; the 90 degree
// cut and the pixel's own angle are marked.
static void lobePlot(const SpecularLobe& lobe) {
    const float width = ImGui::GetContentRegionAvail().x, height = width * 0.55f;
    const ImVec2 origin = ImGui::GetCursorScreenPos();
    ImDrawList* draw = ImGui::GetWindowDrawList();
    const ImVec2 centre(origin.x + width * 0.5f, origin.y + height - 4);
    const float radius = std::min(width * 0.5f, height) - 6;
    auto at = [&](double angle, double r) {
        return ImVec2(centre.x + float(std::sin(angle) * r * radius),
                      centre.y - float(std::cos(angle) * r * radius));
    };
    draw->AddLine(at(-std::numbers::pi / 2, 1), at(std::numbers::pi / 2, 1),
                  IM_COL32(120, 120, 120, 255));
    constexpr int kSteps = 90;
    for (int model = 0; model < 2; ++model) {
        std::vector<ImVec2> points;
        for (int i = -kSteps; i <= kSteps; ++i) {
            const double a = std::numbers::pi * i / kSteps; // -180..180 degrees
            const double phong =
                std::abs(a) < std::numbers::pi / 2 ? std::pow(std::cos(a), lobe.shininess) : 0.0;
            const double blinn = std::pow(std::cos(a / 2), lobe.shininess);
            points.push_back(at(a / 2, model == 0 ? phong : blinn));
        }
        draw->AddPolyline(points.data(), int(points.size()),
                          model == 0 ? IM_COL32(255, 140, 40, 255) : IM_COL32(90, 170, 255, 255), 0,
                          1.5f);
    }
    // The cut: V.R = 0, a = 90 degrees (drawn at half the angle, as the curves are).
    for (double side : {-1.0, 1.0})
        draw->AddLine(centre, at(side * std::numbers::pi / 4, 1.05), IM_COL32(255, 0, 255, 255));
    const double a = std::acos(std::clamp(lobe.vDotR, -1.0, 1.0));
    draw->AddCircleFilled(at(a / 2, 1.0), 3.5f, IM_COL32(255, 255, 255, 255));
    ImGui::Dummy(ImVec2(width, height));
    ImGui::TextDisabled("Phong (orange), Blinn-Phong (blue)");
    ImGui::TextDisabled("over the angle of R and V;");
    ImGui::TextDisabled("magenta V.R = 0, dot: this pixel");
}

Reaction Panel::build(Controls& controls, WindowView& view, int width, int height,
                      const ProbeReport& probe, const ShaderReport* shader) {
    if (!visible_) return {};
    ImGui_ImplGlfw_NewFrame();
    ImGuiIO& io = ImGui::GetIO();
    // In the target's pixels, whatever the window's size was when GLFW was last asked.
    const ImVec2 scale = io.DisplayFramebufferScale;
    io.DisplaySize = {float(width) / std::max(scale.x, 1e-3f),
                      float(height) / std::max(scale.y, 1e-3f)};
    if (scripted_) {
        io.MousePos = {-FLT_MAX, -FLT_MAX};
        std::fill(std::begin(io.MouseDown), std::end(io.MouseDown), false);
        io.MouseWheel = io.MouseWheelH = 0;
    }
    ImGui::NewFrame();

    // A column at the left edge, the full height: the scene's highlights are mostly central.
    const float panelWidth =
        std::min(io.DisplaySize.x, std::clamp(io.DisplaySize.x * 0.3f, 250.0f, 340.0f));
    ImGui::SetNextWindowPos({0, 0});
    ImGui::SetNextWindowSize({panelWidth, io.DisplaySize.y});
    ImGui::Begin("halfway", nullptr,
                 ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoResize | ImGuiWindowFlags_NoCollapse |
                     ImGuiWindowFlags_NoSavedSettings);
    capturing_ = std::exchange(capture_, false);
    logWindow();
    ImGui::TextDisabled("F1 hides this panel, H prints the keys");
    ImGui::PushItemWidth(-ImGui::GetFontSize() * 7);

    Reaction r;
    if (shader && ImGui::CollapsingHeader("Your shader", ImGuiTreeNodeFlags_DefaultOpen))
        shaderSection(*shader);
    if (ImGui::CollapsingHeader("Settings", ImGuiTreeNodeFlags_DefaultOpen)) {
        if (view.sides() == 1) {
            settings(0, r, controls, view);
        } else if (ImGui::BeginTabBar("sides")) {
            for (int side = 0; side < view.sides(); ++side) {
                const std::string name = view.sideName(side);
                const std::string label =
                    name + (view.keysSide() == side ? " (keys)" : "") + "###" + name;
                if (ImGui::BeginTabItem(label.c_str())) {
                    settings(side, r, controls, view);
                    ImGui::EndTabItem();
                }
            }
            ImGui::EndTabBar();
        }
    }
    if (ImGui::CollapsingHeader("Frame time", ImGuiTreeNodeFlags_DefaultOpen)) frameGraph();
    if (ImGui::CollapsingHeader("Built", ImGuiTreeNodeFlags_DefaultOpen)) logLines();
    if (probe.rows.empty()) ImGui::TextDisabled("Probe: point at the scene, a click pins it");
    ImGui::PopItemWidth();
    keepWindowLog();
    ImGui::End();
    if (!probe.rows.empty()) probeColumn(probe, panelWidth);
    capturing_ = false;
    ImGui::Render();
    return r;
}

// ImGui logs a window's text from its Begin to its End, which ends the log: each window's is
// kept before its End.
void Panel::logWindow() {
    if (capturing_) ImGui::LogToBuffer();
}

void Panel::keepWindowLog() {
    if (capturing_) text_ += std::string(GImGui->LogBuffer.c_str()) + "\n";
}

// The probe in a column of its own at the right edge, as tall as its rows and plot: at
// 1280x720 a pixel lit by one light is seen whole, with no scrolling past the settings first.
void Panel::probeColumn(const ProbeReport& probe, float width) {
    const ImVec2 display = ImGui::GetIO().DisplaySize;
    ImGui::SetNextWindowPos({display.x - width, 0});
    ImGui::SetNextWindowSizeConstraints({width, 0}, {width, display.y});
    ImGui::Begin("Probe", nullptr,
                 ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoResize | ImGuiWindowFlags_NoCollapse |
                     ImGuiWindowFlags_NoSavedSettings | ImGuiWindowFlags_AlwaysAutoResize);
    logWindow();
    ImGui::TextUnformatted(probe.pixel.c_str());
    if (ImGui::BeginTable("probe", 2, ImGuiTableFlags_SizingStretchProp)) {
        for (const auto& [name, value] : probe.rows) {
            ImGui::TableNextRow();
            ImGui::TableNextColumn();
            ImGui::TextUnformatted(name.c_str());
            ImGui::TableNextColumn();
            ImGui::TextUnformatted(value.c_str());
        }
        ImGui::EndTable();
    }
    if (probe.lobe) lobePlot(*probe.lobe);
    keepWindowLog();
    ImGui::End();
}

void Panel::settings(int sideIndex, Reaction& r, Controls& controls, WindowView& shown) {
    ImGui::PushID(sideIndex);
    const Controls& side = shown.side(sideIndex, controls);
    auto change = [&](auto edit) { r |= shown.edit(sideIndex, controls, edit); };

    scene::SpecularModel model = side.specularModel();
    if (combo("specular", model, model))
        change([model](Controls& c) { return c.setSpecularModel(model); });
    float exponent = float(side.shininess());
    if (ImGui::SliderFloat("exponent", &exponent, 0.1f, 1024.0f, "%.3g",
                           ImGuiSliderFlags_Logarithmic | ImGuiSliderFlags_AlwaysClamp))
        change([exponent](Controls& c) { return c.setShininess(exponent); });
    // B's behaviour: the other model at the exponent that keeps the highlight's size.
    if (ImGui::Button(model == scene::SpecularModel::Phong ? "Blinn-Phong, exponent x4 (B)"
                                                           : "Phong, exponent / 4 (B)"))
        change([](Controls& c) { return c.switchModelFourTimes(); });

    const scene::ResolvedOutput& out = side.output();
    scene::GammaMode gamma = out.gamma;
    if (combo("gamma", gamma, gamma)) change([gamma](Controls& c) { return c.setGamma(gamma); });
    scene::Transfer transfer = out.transfer;
    if (combo("transfer", transfer, transfer))
        change([transfer](Controls& c) { return c.setTransfer(transfer); });
    float gammaValue = float(out.gammaValue);
    if (ImGui::SliderFloat("gamma value", &gammaValue, 0.1f, 10.0f, "%.3g",
                           ImGuiSliderFlags_Logarithmic | ImGuiSliderFlags_AlwaysClamp))
        change([gammaValue](Controls& c) { return c.setGammaValue(gammaValue); });
    scene::TextureDecode decode = out.textureDecode;
    if (combo("texture decode", decode, decode))
        change([decode](Controls& c) { return c.setTextureDecode(decode); });
    scene::Attenuation attenuation = side.attenuation();
    if (combo("attenuation", attenuation, attenuation))
        change([attenuation](Controls& c) { return c.setAttenuation(attenuation); });
    scene::Intermediate intermediate = out.intermediate;
    if (combo("intermediate", intermediate, intermediate))
        change([intermediate](Controls& c) { return c.setIntermediate(intermediate); });
    scene::View view = out.view;
    if (combo("view", view, view)) change([view](Controls& c) { return c.setView(view); });
    // The maps' settings would change nothing in a scene without maps: not shown there.
    if (side.hasMaps()) {
        scene::Maps maps = out.maps;
        if (combo("maps", maps, maps)) change([maps](Controls& c) { return c.setMaps(maps); });
        scene::MapDecode mapDecode = scene::MapDecode::Linear;
        if (combo("map decode", out.mapDecode, mapDecode, "each map's encoding"))
            change([mapDecode](Controls& c) { return c.setMapDecode(mapDecode); });
    }
    // A view of several sides keeps the shaders its sides were made with.
    ImGui::BeginDisabled(shown.sides() > 1);
    scene::ShaderKind shader = side.shader();
    if (combo("shader", shader, shader))
        change([shader](Controls& c) { return c.setShader(shader); });
    ImGui::EndDisabled();

    const auto& lights = side.lights();
    for (std::size_t i = 0; i < side.lightCount(); ++i) {
        char label[96];
        const auto& p = lights[i].position;
        std::snprintf(label, sizeof label, "light %zu at (%.3g, %.3g, %.3g)", i + 1, p.x, p.y, p.z);
        bool on = side.lightOn(i);
        if (ImGui::Checkbox(label, &on)) change([i, on](Controls& c) { return c.setLight(i, on); });
    }
    ImGui::PopID();
}

namespace {

// The last `count` samples of a ring whose next write is at `next`, oldest first.
template <typename T, std::size_t N>
void unroll(const std::array<T, N>& ring, int next, int count, std::array<T, N>& out) {
    const int offset = count == int(N) ? next : 0;
    for (int i = 0; i < count; ++i)
        out[std::size_t(i)] = ring[std::size_t((offset + i) % int(N))];
}

template <std::size_t N> float median(std::array<float, N> values, int count) {
    const auto middle = values.begin() + count / 2;
    std::nth_element(values.begin(), middle, values.begin() + count);
    return *middle;
}

template <std::size_t N> float largest(const std::array<float, N>& values, int count) {
    return *std::max_element(values.begin(), values.begin() + count);
}

constexpr ImU32 kSceneColor = IM_COL32(110, 200, 110, 255);
constexpr ImU32 kGammaColor = IM_COL32(255, 160, 60, 255);

} // namespace

void Panel::frameGraph() {
    // The graphs shown change four times a second, not every frame: an unchanged panel is not
    // drawn again (the overlay copies the last one).
    if (graphCount_ > 0 && ImGui::GetTime() - shownAt_ >= 0.25) {
        shownAt_ = ImGui::GetTime();
        unroll(frameMs_, graphNext_, graphCount_, shownMs_);
        shownCount_ = graphCount_;
        shownTop_ = largest(shownMs_, shownCount_);
        std::snprintf(shownText_, sizeof shownText_, "median %.2f ms, max %.2f",
                      median(shownMs_, shownCount_), shownTop_);
        unroll(gpuMs_.scene, gpuNext_, gpuCount_, gpuShown_.scene);
        unroll(gpuMs_.gamma, gpuNext_, gpuCount_, gpuShown_.gamma);
        unroll(gpuMs_.total, gpuNext_, gpuCount_, gpuShown_.total);
        unroll(gpuMs_.hasGamma, gpuNext_, gpuCount_, gpuShown_.hasGamma);
        gpuShownCount_ = gpuCount_;
        gpuShownGamma_ =
            std::any_of(gpuShown_.hasGamma.begin(), gpuShown_.hasGamma.begin() + gpuShownCount_,
                        [](bool has) { return has; });
        if (gpuShownCount_ > 0) {
            gpuShownTop_ = largest(gpuShown_.total, gpuShownCount_);
            std::snprintf(gpuShownText_, sizeof gpuShownText_, "median %.2f ms, scene %.2f",
                          median(gpuShown_.total, gpuShownCount_),
                          median(gpuShown_.scene, gpuShownCount_));
        }
    }
    if (shownCount_ == 0) return;
    ImGui::PlotLines("##frames", shownMs_.data(), shownCount_, 0, shownText_, 0.0f,
                     shownTop_ * 1.2f,
                     {ImGui::GetContentRegionAvail().x, ImGui::GetFontSize() * 4});
    ImGui::TextDisabled("CPU frame time, last %d frames", kGraphFrames);
    gpuGraph();
}

// The GPU's frame and its passes as lines over one plot: each drawn over the one before with
// a transparent background.
void Panel::gpuGraph() {
    if (gpuShownCount_ == 0) {
        ImGui::TextDisabled("GPU pass times: none (a split view, or no timestamps)");
        return;
    }
    struct Series {
        const float* values;
        ImU32 color;
    };
    std::vector<Series> series = {{gpuShown_.total.data(), ImGui::GetColorU32(ImGuiCol_PlotLines)},
                                  {gpuShown_.scene.data(), kSceneColor}};
    if (gpuShownGamma_) series.push_back({gpuShown_.gamma.data(), kGammaColor});
    const ImVec2 at = ImGui::GetCursorPos();
    const ImVec2 size{ImGui::GetContentRegionAvail().x, ImGui::GetFontSize() * 4};
    for (std::size_t i = 0; i < series.size(); ++i) {
        ImGui::SetCursorPos(at);
        ImGui::PushID(int(i));
        ImGui::PushStyleColor(ImGuiCol_PlotLines, series[i].color);
        if (i > 0) ImGui::PushStyleColor(ImGuiCol_FrameBg, IM_COL32(0, 0, 0, 0));
        ImGui::PlotLines("##gpu", series[i].values, gpuShownCount_, 0,
                         i == 0 ? gpuShownText_ : nullptr, 0.0f, gpuShownTop_ * 1.2f, size);
        ImGui::PopStyleColor(i > 0 ? 2 : 1);
        ImGui::PopID();
    }
    ImGui::TextDisabled("GPU frame,");
    ImGui::SameLine();
    ImGui::TextColored(ImColor(kSceneColor), "scene pass");
    if (gpuShownGamma_) {
        ImGui::SameLine();
        ImGui::TextColored(ImColor(kGammaColor), "gamma pass");
    }
}

void Panel::shaderSection(const ShaderReport& shader) {
    ImGui::TextWrapped("%s: %s", shader.files.c_str(), shader.state.c_str());
    if (!shader.errors.empty()) {
        ImGui::TextDisabled("a click prints the message whole on stderr");
        ImGui::PushStyleColor(ImGuiCol_Text, ImVec4(1.0f, 0.45f, 0.4f, 1.0f));
        for (std::size_t i = 0; i < shader.errors.size(); ++i) {
            ImGui::PushID(int(i));
            if (ImGui::Selectable(shader.errors[i].c_str()))
                std::fprintf(stderr, "halfway: %s\n", shader.errors[i].c_str());
            ImGui::PopID();
        }
        ImGui::PopStyleColor();
    }
    if (shader.exercise.empty()) return;
    ImGui::Separator();
    if (shader.verdict.empty()) {
        ImGui::TextWrapped("exercise %s: %s", shader.exercise.c_str(),
                           shader.grading ? "checking..." : "waiting for a shader that compiles");
        return;
    }
    ImGui::TextColored(shader.pass ? ImVec4(0.4f, 0.9f, 0.4f, 1.0f)
                                   : ImVec4(1.0f, 0.5f, 0.4f, 1.0f),
                       "exercise %s: %s%s", shader.exercise.c_str(), shader.pass ? "PASS" : "FAIL",
                       shader.grading ? " (checking the new save...)" : "");
    for (std::size_t i = 0; i < shader.cases.size(); ++i) {
        ImGui::Bullet();
        // The case the window shows stands out; the others are greyed, as a reminder that the
        // grade covers views the learner may not be looking at.
        if (int(i) == shader.caseOnScreen) {
            ImGui::TextWrapped("%s (on screen)", shader.cases[i].c_str());
        } else {
            ImGui::PushStyleColor(ImGuiCol_Text, ImGui::GetStyleColorVec4(ImGuiCol_TextDisabled));
            ImGui::TextWrapped("%s", shader.cases[i].c_str());
            ImGui::PopStyleColor();
        }
    }
    ImGui::TextWrapped("%s", shader.verdict.c_str());
}

void Panel::logLines() {
    ImGui::BeginChild("log", {0, ImGui::GetTextLineHeightWithSpacing() * 6}, true);
    for (const std::string& line : log_)
        ImGui::TextWrapped("%s", line.c_str());
    if (logGrew_) ImGui::SetScrollHereY(1.0f);
    logGrew_ = false;
    ImGui::EndChild();
}

} // namespace halfway::app
