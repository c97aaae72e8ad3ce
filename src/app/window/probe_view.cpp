// The window's pixel probe: the reference's numbers at a pixel, as the panel's rows.
#include "app/window/probe_view.h"

#include <cstdio>
#include <cstring>
#include <limits>
#include <utility>
#include <vector>

namespace halfway::app {
namespace {

// The panel's rows for a probed pixel: what makes Phong's highlight end where it does.
ProbeReport probeReport(const reference::PixelProbe& p, bool pinned, double shininess) {
    ProbeReport report;
    report.pixel = std::to_string(p.x) + ", " + std::to_string(p.y) + (pinned ? " (pinned)" : "");
    char text[160];
    auto vec = [&](const glm::dvec3& v) {
        std::snprintf(text, sizeof text, "%.4f %.4f %.4f", v.x, v.y, v.z);
        return std::string(text);
    };
    auto num = [&](double v) {
        std::snprintf(text, sizeof text, "%.6g", v);
        return std::string(text);
    };
    report.rows.push_back({"object", p.object ? std::to_string(*p.object) : "background"});
    if (p.position) report.rows.push_back({"position", vec(*p.position)});
    if (p.normal) report.rows.push_back({"normal N", vec(*p.normal)});
    report.rows.push_back({"view V", vec(p.view)});
    for (const reference::LightProbe& l : p.lights) {
        const std::string n = "light " + std::to_string(l.index + 1) + (l.enabled ? "" : " (off)");
        report.rows.push_back({n + " L", vec(l.toLight)});
        report.rows.push_back({"  distance, att", num(l.distance) + ", " + num(l.attenuation)});
        report.rows.push_back({"  N.L", num(l.nDotL)});
        report.rows.push_back({"  R", vec(l.reflect)});
        report.rows.push_back({"  V.R", num(l.vDotR)});
        report.rows.push_back({"  H", vec(l.halfway)});
        report.rows.push_back({"  N.H", num(l.nDotH)});
        report.rows.push_back({"  Phong, Blinn-Phong", num(l.phong) + ", " + num(l.blinnPhong)});
        report.rows.push_back({"  Phong cut off", l.cutOff ? "yes (V.R <= 0 < N.H)" : "no"});
    }
    if (p.object && !p.lights.empty())
        report.lobe = SpecularLobe{.vDotR = p.lights.front().vDotR, .shininess = shininess};
    report.rows.push_back({"radiance", vec(p.radiance)});
    return report;
}

} // namespace

ProbeView::ProbeView(const vk::Context& context, int slots, const std::string& pin, int width,
                     int height)
    : readback_(context, slots), slots_(std::size_t(slots)) {
    if (pin.empty()) return;
    pinned_ = parsePixel(pin, "--probe");
    checkPixel(*pinned_, "--probe", pin, width, height);
}

void ProbeView::update(const Controls& controls, std::optional<Pixel> hovered, int width,
                       int height) {
    const std::optional<Pixel> at = pinned_ ? pinned_ : hovered;
    if (!at || at->x >= width || at->y >= height) return;
    const scene::Camera& c = controls.scene().camera;
    char camera[160];
    std::snprintf(camera, sizeof camera, "%d,%d %dx%d %.9g,%.9g,%.9g %.9g,%.9g,%.9g %.9g",
                  int(at->x), int(at->y), width, height, c.position.x, c.position.y, c.position.z,
                  c.target.x, c.target.y, c.target.z, c.fovY);
    // The title's description and what it leaves out that changes the reference's code.
    const scene::ResolvedOutput& out = controls.output();
    std::snprintf(camera + std::strlen(camera), sizeof camera - std::strlen(camera), " %s %.9g %s",
                  std::string(scene::name(out.transfer)).c_str(), out.gammaValue,
                  std::string(scene::name(out.intermediate)).c_str());
    const std::string key = std::string(camera) + controls.describe();
    const bool due = pinned_ || Clock::now() - lastTime_ > std::chrono::milliseconds(250);
    if (key == probedKey_ || !due) return;
    const scene::Scene& scene = controls.sceneWithEveryLight();
    probed_ = reference::probePixel(scene,
                                    {.width = width, .height = height, .output = controls.output()},
                                    int(at->x), int(at->y), controls.lightsOn());
    probedKey_ = key;
    lastTime_ = Clock::now();
    reference_ = probeReport(
        *probed_, pinned_.has_value(),
        probed_->object ? scene.objects[std::size_t(*probed_->object)].material.specular.shininess
                        : 1.0);
    rebuildReport();
}

// The codes first, where a column too long for the window still shows them: the reference's
// and, once a frame drawn at the pinned pixel has been read back, the drawn one and their
// difference; then the reference's numbers.
void ProbeView::rebuildReport() {
    report_ = reference_;
    if (!probed_) return;
    auto codes = [](const std::array<int, 3>& c, bool sign) {
        char text[48];
        std::snprintf(text, sizeof text, sign ? "%+d %+d %+d" : "%d %d %d", c[0], c[1], c[2]);
        return std::string(text);
    };
    std::vector<std::pair<std::string, std::string>> rows = {
        {"reference code", codes(probed_->code, false)}};
    if (pinned_ && drawn_ && drawn_->pixel == Pixel{probed_->x, probed_->y}) {
        std::array<int, 3> difference{};
        for (int c = 0; c < 3; ++c)
            difference[c] = drawn_->code[c] - probed_->code[c];
        rows.push_back({drawn_->learner ? "your shader's code" : "halfway's code",
                        codes(drawn_->code, false)});
        rows.push_back({"code difference", codes(difference, true)});
    }
    report_.rows.insert(report_.rows.begin(), rows.begin(), rows.end());
}

std::optional<Pixel> ProbeView::drawnPixel(::vk::Extent2D extent) const {
    if (!pinned_ || pinned_->x >= extent.width || pinned_->y >= extent.height) return std::nullopt;
    return pinned_;
}

void ProbeView::recordDrawn(const ::vk::raii::CommandBuffer& cmd, int slot, Pixel pixel,
                            ::vk::Image image, ::vk::Format format, vk::ImageState before,
                            vk::ImageState after, bool learner, int frame) {
    readback_.record(cmd, slot, image, format, int(pixel.x), int(pixel.y), before, after);
    slots_.at(std::size_t(slot)) = Drawn{.pixel = pixel, .learner = learner, .frame = frame};
}

void ProbeView::takeDrawn(int slot) {
    std::optional<Drawn>& copied = slots_.at(std::size_t(slot));
    const auto code = readback_.read(slot);
    if (!copied || !code) return;
    for (int c = 0; c < 3; ++c)
        copied->code[c] = (*code)[std::size_t(c)];
    drawn_ = std::exchange(copied, std::nullopt);
    rebuildReport();
}

void ProbeView::readRadiance(const render::LinearReadback& linear, int frame) {
    if (!pinned_ || pinned_->x >= linear.width || pinned_->y >= linear.height) return;
    const std::array<float, 3> value = linear.at(int(pinned_->x), int(pinned_->y));
    radiance_ = Radiance{.pixel = *pinned_, .frame = frame};
    for (int c = 0; c < 3; ++c)
        radiance_->value[std::size_t(c)] = value[std::size_t(c)];
}

std::string ProbeView::exitField() const {
    if (!pinned_ || !probed_) return "";
    std::optional<DevicePixel> device;
    if (drawn_ && drawn_->pixel == Pixel{probed_->x, probed_->y}) {
        device = DevicePixel{.code = drawn_->code};
        // The radiance of the same frame, where it was a screenshot's with an EXR.
        const bool same =
            radiance_ && radiance_->frame == drawn_->frame && radiance_->pixel == drawn_->pixel;
        for (int c = 0; c < 3; ++c)
            device->radiance[std::size_t(c)] =
                same ? radiance_->value[std::size_t(c)] : std::numeric_limits<double>::quiet_NaN();
    }
    return ",\"probe\":" + probeJson(*probed_, device).dump();
}

} // namespace halfway::app
