// The window's frame loop: input, update, record, overlay, deliver.
#include "app/window/window_loop.h"

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <thread>

#include "app/exercise/grader.h"
#include "app/frame_stats.h"
#include "app/output_paths.h"
#include "app/window/split_view.h"
#include "base/error.h"
#include "image/image.h"

namespace halfway::app {
namespace {

constexpr int kFramesInFlight = 2;
// How many frames the settings stay the same before the other view is built ahead for them:
// a key's own frames and the compiles it queues come first.
constexpr int kAheadFrames = 30;

int windowWidth(GLFWwindow* window) {
    int width = 0, height = 0;
    glfwGetWindowSize(window, &width, &height);
    return width;
}

// Whether Mesa keeps a shader cache: MESA_SHADER_CACHE_DISABLE read as Mesa reads a boolean.
bool mesaCacheOn() {
    const char* disable = std::getenv("MESA_SHADER_CACHE_DISABLE");
    if (!disable) return true;
    std::string value = disable;
    std::ranges::transform(value, value.begin(), [](unsigned char c) { return std::tolower(c); });
    return !(value == "1" || value == "true" || value == "y" || value == "yes");
}

// A CPU device builds a pipeline's code at its first draw (app/window/cache_warmer.h); other
// devices build it with the pipeline.
std::unique_ptr<CacheWarmer> makeWarmer(const LoopOptions& options, const RenderOptions& render,
                                        const vk::Context& context, const Controls& controls) {
    if (!options.cacheWarmer || !context.cpu() || !mesaCacheOn()) return nullptr;
    // What is one key away at nice 19: at nice 0, interleaved key runs without vsync showed a
    // median frame 30-40% longer; at 19 the medians stayed within noise. What a key asked for
    // at nice 0: the frames wait for it.
    return std::make_unique<CacheWarmer>(
        [device = render.device] { return openDevice(device, {}); }, controls.scene(),
        controls.shading(), 19, 0);
}

} // namespace

std::vector<ScriptedResize> parseResize(const std::string& text) {
    std::vector<ScriptedResize> resizes;
    std::size_t from = 0;
    while (from < text.size()) {
        const std::size_t comma = std::min(text.find(',', from), text.size());
        const std::string item = text.substr(from, comma - from);
        ScriptedResize r;
        char tail = 0;
        if (std::sscanf(item.c_str(), "%d:%dx%d%c", &r.frame, &r.width, &r.height, &tail) != 3 ||
            r.frame < 0 || r.width < 1 || r.height < 1)
            throwInput("--resize-at: \"" + item + "\" is not FRAME:WxH (e.g. 10:640x480)");
        resizes.push_back(r);
        from = comma + 1;
    }
    return resizes;
}

// A small text file, written at once (the panel's text, for tests).
void writeText(const std::filesystem::path& file, const std::string& text) {
    std::ofstream out(file, std::ios::binary);
    out << text;
    if (!out) throwIo(file.string() + ": cannot be written");
}

ShotFiles shotFiles(const std::filesystem::path& file, bool exr) {
    const bool exrNamed = hasExtension(file, ".exr");
    std::filesystem::path base = file;
    if (exrNamed || hasExtension(file, ".png")) base.replace_extension();
    if (exrNamed) return {std::filesystem::path(base).concat(".png"), file};
    return {file, exr ? std::filesystem::path(base).concat(".exr") : std::filesystem::path()};
}

WindowInput::WindowInput(GLFWwindow* window) {
    glfwSetWindowUserPointer(window, this);
    glfwSetKeyCallback(window, [](GLFWwindow* w, int key, int, int action, int) {
        if (action == GLFW_PRESS)
            static_cast<WindowInput*>(glfwGetWindowUserPointer(w))->pressed.push_back(key);
    });
    glfwSetScrollCallback(window, [](GLFWwindow* w, double, double y) {
        static_cast<WindowInput*>(glfwGetWindowUserPointer(w))->scroll += y;
    });
}

WindowLoop::WindowLoop(const LoopOptions& options, const RenderOptions& render, Prepared left,
                       std::optional<Prepared> right)
    : options_(options), verbose_(render.verbose),
      window_(createWindow(left.width, left.height, "halfway")),
      context_(openDevice(render, left,
                          {.instanceExtensions = glfw_.instanceExtensions(),
                           .swapchain = true,
                           .hostMemoryImport = true})),
      controls_(std::move(left)), input_(window_.get()),
      // A scripted run ignores the pointer.
      panel_(window_.get(), options.ui, options.frames > 0),
      probe_(context_, kFramesInFlight, options.probe, controls_.width(), controls_.height()),
      presenter_(createPresenter(context_, window_.get(),
                                 {.path = options.present,
                                  .framesInFlight = kFramesInFlight,
                                  .vsync = options.vsync,
                                  .faults = options.faults,
                                  .log = [this](const std::string& line) { verbose(line); }})),
      warmer_(makeWarmer(options, render, context_, controls_)),
      single_(std::make_unique<SingleView>(
          context_, controls_, kFramesInFlight, warmer_.get(),
          ViewLog{.verbose = [this](const std::string& line) { verbose(line); },
                  .panel = [this](const std::string& line) { panel_.log(frame_, line); }})),
      other_(std::make_unique<SplitView>(context_, single_->resources(), controls_,
                                         right ? Controls(std::move(*right)) : controls_,
                                         kFramesInFlight)),
      view_(right ? other_.get() : single_.get()),
      overlay_(context_, kFramesInFlight), idle_{context_.device} {
    verbose("renderer built at frame 0");
    const render::ShaderFiles& files = controls_.files();
    if (files.empty()) return;
    shadings_.push_back(controls_.shading().file);
    timeout_ = render.timeout;
    context_.frameOverdue = [this] { frameOverdue(); };
    reloader_ = std::make_unique<ShaderReloader>(files, shaderLibrary());
    shaderReport_.files = files.describe();
    shaderReport_.state = "drawn; a save of the file draws it again";
    verbose("watching " + files.describe());
    if (!options.exercise || !files.fragment) return;
    check_ = std::make_unique<exercise::LiveCheck>(*options.exercise, render.device,
                                                   files.fragment->string(), render.timeout);
    check_->submit(controls_.shading().file, 0);
    for (const exercise::Case& c : options.exercise->cases)
        caseScenes_.push_back(exercise::prepareCase(*options.exercise, c).scene);
    shaderReport_.exercise = options.exercise->name;
    shaderReport_.grading = true;
}

void WindowLoop::takeReload() {
    if (check_)
        if (auto verdict = check_->take()) {
            shaderReport_.grading = false;
            shaderReport_.pass = verdict->pass;
            shaderReport_.verdict =
                verdict->error.empty() ? verdict->summary : "the check failed: " + verdict->error;
            shaderReport_.cases = verdict->cases;
            verbose("exercise " + shaderReport_.exercise + " (save " +
                    std::to_string(verdict->serial) + ", " + std::to_string(int(verdict->ms)) +
                    " ms): " + shaderReport_.verdict);
        }
    if (!reloader_) return;
    std::optional<ShaderReload> reload = reloader_->take();
    if (!reload) return;
    char took[160];
    if (!reload->shading) {
        // The last good shader keeps drawing; the messages are the panel's.
        shaderReport_.errors = reload->errors;
        std::snprintf(took, sizeof took,
                      "does not compile (save %d): %zu message%s; the last good shader draws",
                      reload->serial, reload->errors.size(), reload->errors.size() == 1 ? "" : "s");
        shaderReport_.state = took;
        panel_.log(frame_, shaderReport_.files + " " + took);
        verbose(shaderReport_.files + " " + took);
        for (const std::string& line : reload->errors)
            verbose(line);
        return;
    }
    shaderReport_.errors.clear();
    std::snprintf(took, sizeof took, "compiled (save %d) in %.1f ms; its pipeline compiling",
                  reload->serial, reload->compileMs);
    shaderReport_.state = took;
    shadings_.push_back(reload->shading);
    controls_.setFile(reload->shading);
    if (check_) {
        checkAfterDraw_ = CheckAfterDraw{reload->shading, reload->serial};
        shaderReport_.grading = true;
    }
    if (!reloadFrames_) reloadSlowest_ = 0;
    reloadFrames_ = {reload->serial, -1};
    reloading_ = std::move(reload);
    reloadTaken_ = Clock::now();
}

void WindowLoop::submitCheck() {
    if (!checkAfterDraw_) return;
    check_->submit(checkAfterDraw_->shading, checkAfterDraw_->serial);
    checkAfterDraw_.reset();
}

int WindowLoop::caseOnScreen() const {
    const scene::Scene& shown = controls_.sceneWithEveryLight();
    for (std::size_t i = 0; i < caseScenes_.size(); ++i) {
        const scene::Scene& c = caseScenes_[i];
        const scene::Camera &a = shown.camera, &b = c.camera;
        bool same = a.position == b.position && a.target == b.target && a.up == b.up &&
                    a.fovY == b.fovY && shown.lights.size() == c.lights.size() &&
                    shown.objects.size() == c.objects.size();
        for (std::size_t k = 0; same && k < c.lights.size(); ++k)
            same = shown.lights[k].position == c.lights[k].position;
        for (std::size_t k = 0; same && k < c.objects.size(); ++k)
            same = shown.objects[k].material.specular.shininess ==
                   c.objects[k].material.specular.shininess;
        if (same) return int(i);
    }
    return -1;
}

void WindowLoop::frameOverdue() {
    // The frames in flight with a shader already given up on run long too.
    const auto& file = controls_.shading().file;
    if (overdue_ || !file || givenUp(file)) return;
    overdue_ = Clock::now();
    char line[320];
    std::snprintf(line, sizeof line,
                  "halfway: %s did not finish a frame within %g s (--timeout): it may loop for "
                  "ever; waiting for the device to end it",
                  shaderReport_.files.c_str(), timeout_);
    glfwSetWindowTitle(window_.get(), line);
    std::fprintf(stderr, "%s\n", line);
}

bool WindowLoop::givenUp(const std::shared_ptr<const render::ForwardShading>& shading) const {
    return std::find(overdueShadings_.begin(), overdueShadings_.end(), shading) !=
           overdueShadings_.end();
}

void WindowLoop::leaveOverdueShader() {
    const double seconds = std::chrono::duration<double>(Clock::now() - *overdue_).count();
    overdue_.reset();
    overdueShadings_.push_back(controls_.shading().file);
    // The newest shading drawn before that is not given up on; none: halfway's own.
    std::shared_ptr<const render::ForwardShading> good;
    for (auto it = shadings_.rbegin(); it != shadings_.rend() && !good; ++it)
        if (!givenUp(*it)) good = *it;
    controls_.setFile(good);
    reloading_.reset();
    char line[320];
    std::snprintf(line, sizeof line,
                  "does not finish a frame within %g s (--timeout; it ended %.1f s later): it may "
                  "loop for ever; %s draws, a save draws yours again",
                  timeout_, seconds, good ? "the last good shader" : "halfway's own shader");
    shaderReport_.state = line;
    panel_.log(frame_, shaderReport_.files + " " + line);
    std::fprintf(stderr, "halfway: %s %s\n", shaderReport_.files.c_str(), line);
}

void WindowLoop::reloadDrawn(const ShaderReload& reload) {
    const auto now = Clock::now();
    if (reloadFrames_) reloadFrames_->second = frame_;
    auto ms = [](Clock::duration d) {
        return std::chrono::duration<double, std::milli>(d).count();
    };
    // The split view draws a new shading once compiled; the single view waits for its code.
    const double code = view_ == single_.get() ? single_->codeWaitMs() : 0;
    char line[320];
    std::snprintf(line, sizeof line,
                  "%s reloaded (save %d): glslang %.1f ms, compile %.1f ms, pipeline %.1f ms, "
                  "its code %.1f ms more; %.1f ms from the save seen to the first frame drawn "
                  "with it",
                  shaderReport_.files.c_str(), reload.serial, reload.glslangMs, reload.compileMs,
                  ms(now - reloadTaken_) - code, code, ms(now - reload.seen));
    verbose(line);
    panel_.log(frame_, line);
    std::snprintf(line, sizeof line, "drawn (save %d), %.0f ms after the save", reload.serial,
                  ms(now - reload.seen));
    shaderReport_.state = line;
}

void WindowLoop::verbose(const std::string& line) const {
    if (verbose_) std::fprintf(stderr, "halfway: window: %s\n", line.c_str());
}

void WindowLoop::run() {
    last_ = Clock::now();
    while (options_.frames == 0 || frame_ < options_.frames) {
        const std::optional<FrameInput> in = input();
        if (!in) break;
        const std::optional<FramePlan> plan = update(*in);
        if (!plan) continue; // minimized: nothing to present to
        const std::optional<present::Frame> f = record(*plan);
        if (!f) continue; // out of date: the next pass recreates the swapchain
        overlay(*plan, *f);
        deliver(*plan, *f);
    }
    context_.device.waitIdle();
    if (lastSlot_) probe_.takeDrawn(*lastSlot_); // the last frame's code, for the exit line
    shots_.finish(); // the last frame's files exist before the exit line
    if (!warmer_) return;
    const std::string failure = warmer_->failure();
    verbose("the cache warmer drew " + std::to_string(warmer_->drawn()) + " settings" +
            (failure.empty() ? "" : "; " + failure));
}

std::optional<WindowLoop::FrameInput> WindowLoop::input() {
    glfwPollEvents();
    if (glfwWindowShouldClose(window_.get())) return std::nullopt;
    FrameInput in;
    if (paceMs_ > 0)
        std::this_thread::sleep_until(last_ +
                                      std::chrono::microseconds(std::int64_t(paceMs_ * 1e3)));
    const auto now = Clock::now();
    in.dt = std::chrono::duration<double>(now - last_).count();
    last_ = now;

    const bool rightHeld = !panel_.wantsMouse() &&
                           glfwGetMouseButton(window_.get(), GLFW_MOUSE_BUTTON_RIGHT) == GLFW_PRESS;
    if (!keys(rightHeld, in.reaction)) return std::nullopt;
    for (const ScriptedResize& to : options_.resizes)
        if (frame_ == to.frame) glfwSetWindowSize(window_.get(), to.width, to.height);

    // The LearnOpenGL camera: look while the right button is held, move with WASD meanwhile.
    glfwGetCursorPos(window_.get(), &in.x, &in.y);
    if (rightHeld) {
        if (looking_) controls_.look((in.x - lastX_) * 0.1, (lastY_ - in.y) * 0.1);
        auto held = [&](int key) { return glfwGetKey(window_.get(), key) == GLFW_PRESS; };
        const double step = controls_.moveSpeed() * std::min(in.dt, 0.1);
        controls_.move(step * (held(GLFW_KEY_W) - held(GLFW_KEY_S)),
                       step * (held(GLFW_KEY_D) - held(GLFW_KEY_A)));
    }
    looking_ = rightHeld;
    lastX_ = in.x;
    lastY_ = in.y;
    // After the keys: F1 may have hidden the panel, and a hidden panel wants nothing.
    in.pointerFree = !panel_.wantsMouse();
    if (in.pointerFree) {
        int windowW = 0, windowH = 0, fbWidth = 0, fbHeight = 0;
        glfwGetWindowSize(window_.get(), &windowW, &windowH);
        glfwGetFramebufferSize(window_.get(), &fbWidth, &fbHeight);
        const double scale = double(fbWidth) / std::max(windowW, 1);
        view_->pointer(in.x * scale, in.y * scale,
                       {std::uint32_t(fbWidth), std::uint32_t(fbHeight)},
                       glfwGetMouseButton(window_.get(), GLFW_MOUSE_BUTTON_LEFT) == GLFW_PRESS);
    }
    // The camera is per-frame data: looking, moving, zooming and orbiting rebuild nothing.
    if (in.pointerFree) controls_.zoom(input_.scroll);
    input_.scroll = 0;
    if (options_.orbit != 0) controls_.orbit(options_.orbit);
    return in;
}

bool WindowLoop::keys(bool rightHeld, Reaction& r) {
    // The keys typed while the panel edits a value are the panel's; scripted keys are not.
    std::vector<int> keys;
    if (!panel_.wantsKeyboard()) keys = std::move(input_.pressed);
    input_.pressed.clear();
    // Scripted keys are pressed once per frame number, though an iteration that presents
    // nothing (minimized, out of date) comes back to the same frame.
    if (frame_ > scriptedUpTo_) {
        for (const auto& k : options_.script)
            if (k.frame == frame_) keys.push_back(k.key);
        scriptedUpTo_ = frame_;
    }
    bool quit = false;
    for (int key : keys) {
        const std::optional<KeyPress> press = keyPress(key);
        if (!press) continue;
        if (rightHeld && (key == GLFW_KEY_A || key == GLFW_KEY_D))
            continue; // strafing, not attenuation or the difference view
        switch (press->action) {
        case KeyAction::Panel:
            panel_.toggle();
            break;
        case KeyAction::SwapView:
            swapViews();
            break;
        case KeyAction::Screenshot:
            pendingShot_ = true;
            break;
        case KeyAction::Help:
            std::fputs(controlsHelp().c_str(), stdout);
            std::fflush(stdout);
            break;
        case KeyAction::Quit:
            quit = true;
            break;
        default:
            r |= view_->key(*press, controls_);
        }
    }
    return !quit;
}

void WindowLoop::swapViews() {
    // The other view's frames start at the next update; the left half keeps these settings.
    view_ = view_ == single_.get() ? other_.get() : static_cast<WindowView*>(single_.get());
    view_->enter(controls_);
    settledSince_ = frame_;
}

std::optional<WindowLoop::FramePlan> WindowLoop::update(const FrameInput& in) {
    if (overdue_) leaveOverdueShader();
    int fbWidth = 0, fbHeight = 0;
    glfwGetFramebufferSize(window_.get(), &fbWidth, &fbHeight);
    if (fbWidth == 0 || fbHeight == 0) {
        glfwWaitEvents();
        return std::nullopt;
    }
    // The probe reads a frame of one setting. It follows the pointer, and a click pins it,
    // outside scripted runs only.
    const bool oneSetting = view_->oneSetting();
    const bool pointerProbes = in.pointerFree && options_.frames == 0;
    const int windowW = std::max(windowWidth(window_.get()), 1);
    const Pixel under{(long long)(in.x * fbWidth / windowW), (long long)(in.y * fbWidth / windowW)};
    if (oneSetting && pointerProbes &&
        glfwGetMouseButton(window_.get(), GLFW_MOUSE_BUTTON_LEFT) == GLFW_PRESS)
        probe_.pin(under);
    if (oneSetting)
        probe_.update(controls_,
                      pointerProbes && in.x >= 0 && in.y >= 0 ? std::optional(under) : std::nullopt,
                      fbWidth, fbHeight);
    // The panel's widgets change the settings as keys do, before this frame is prepared.
    Reaction r = in.reaction;
    // A scripted run's last frame shows the check of the shader it draws (--screenshot-ui).
    if (check_ && options_.frames != 0 && frame_ == options_.frames - 1) {
        submitCheck();
        check_->waitIdle();
    }
    takeReload();
    if (check_) shaderReport_.caseOnScreen = caseOnScreen();
    const bool lastFrame = options_.frames != 0 && frame_ == options_.frames - 1;
    if (lastFrame && !options_.panelText.empty()) panel_.captureText();
    r |= panel_.build(controls_, *view_, fbWidth, fbHeight,
                      oneSetting ? probe_.report() : ProbeReport{},
                      reloader_ ? &shaderReport_ : nullptr);
    if (lastFrame && !options_.panelText.empty()) writeText(options_.panelText, panel_.text());
    if (r.rebuild) {
        ++revision_;
        settledSince_ = frame_;
    }

    FramePlan plan{.dt = in.dt};
    plan.lastFrame = lastFrame;
    const bool lastShot = plan.lastFrame && !options_.screenshot.empty();
    plan.uiShot = plan.lastFrame && !options_.screenshotUi.empty();
    plan.shot = pendingShot_ || lastShot || plan.uiShot;
    if (pendingShot_ || lastShot)
        plan.files = shotFiles(
            pendingShot_
                ? std::filesystem::path("halfway-window-" + std::to_string(shotCount_) + ".png")
                : std::filesystem::path(options_.screenshot),
            (options_.screenshotExr || pendingShot_) && oneSetting);
    plan.linear = plan.shot && !plan.files.exr.empty() && oneSetting; // one setting's radiance

    // Only what changed is rebuilt: the presenter's images for a new size or encoding (a view
    // of several settings draws into UNORM ones); new settings look their pipelines up in the
    // scene resources.
    const bool imagesNew = presenter_->prepare(
        {std::uint32_t(fbWidth), std::uint32_t(fbHeight)},
        oneSetting && scene::implies(controls_.output().gamma).srgbAttachment, r.swapchain);
    overlay_.prepare(presenter_->format(), presenter_->extent());
    const ViewFrame frame{.number = frame_,
                          .format = presenter_->format(),
                          .extent = presenter_->extent(),
                          .eitherEncoding = presenter_->viewsEitherEncoding(),
                          .imagesNew = imagesNew,
                          .rebuild = r.rebuild,
                          .revision = revision_,
                          .shot = plan.shot,
                          .linear = plan.linear};
    view_->prepare(controls_, frame);
    if (reloading_ && (view_ != single_.get() || single_->drawing().file == reloading_->shading))
        plan.reloaded = std::exchange(reloading_, std::nullopt);
    if (checkAfterDraw_ &&
        (view_ != single_.get() || single_->drawing().file == checkAfterDraw_->shading ||
         single_->failed(controls_.shading())))
        submitCheck();
    // V finds the other view ready: it is built once the single view has settled (its settings
    // drawn, what one press away needs queued) and they have stayed the same a while.
    if (view_ == single_.get() && single_->settled() && frame_ - settledSince_ >= kAheadFrames)
        other_->ahead(controls_, frame);
    return plan;
}

std::optional<present::Frame> WindowLoop::record(const FramePlan& plan) {
    std::optional<present::Frame> f = presenter_->begin(frame_, plan.shot);
    if (!f) return f;
    // begin() waited for the slot's last frame: its pass times, and the code it drew at the
    // probed pixel, can be read.
    gpuTimes_ = view_->gpuTimes(f->slot);
    probe_.takeDrawn(f->slot);
    view_->setTiming(panel_.visible()); // only the panel shows the GPU times
    // The probe's copy of its pixel comes between the frame and the panel: the frame is left in
    // TransferSrc for it. Otherwise, with the panel, the frame stays a colour attachment for the
    // overlay, which leaves the image where the presenter wants it.
    const std::optional<Pixel> probed =
        view_->oneSetting() ? probe_.drawnPixel(presenter_->extent()) : std::nullopt;
    const vk::ImageState drawn = probed             ? vk::ImageState::TransferSrc
                                 : panel_.visible() ? vk::ImageState::ColorAttachment
                                                    : f->after;
    view_->record(f->cmd, f->target, drawn, f->slot, controls_);
    if (probed)
        probe_.recordDrawn(f->cmd, f->slot, *probed, f->target.image, presenter_->format(), drawn,
                           panel_.visible() ? drawn : f->after, single_->drawing().file != nullptr,
                           frame_);
    overlayFrom_ = panel_.visible() ? drawn : f->after;
    lastSlot_ = f->slot;
    return f;
}

void WindowLoop::overlay(const FramePlan& plan, const present::Frame& f) {
    if (!panel_.visible()) return;
    // A screenshot's frame is copied before the panel is drawn over it: the presenter's copy of
    // the presented image is then the frame with the panel (--screenshot-ui).
    overlay_.record(f.cmd, {f.target.image, presenter_->extent(), presenter_->format()},
                    overlayFrom_, f.after, plan.shot);
}

void WindowLoop::deliver(const FramePlan& plan, const present::Frame& f) {
    presenter_->present(f);
    if (plan.reloaded) reloadDrawn(*plan.reloaded);
    if (plan.shot) {
        image::Image8 presented = presenter_->screenshot();
        // The frame before the panel, moved rather than copied where it is the one presented.
        image::Image8 frame;
        if (panel_.visible())
            frame = overlay_.copied();
        else if (plan.uiShot)
            frame = presented;
        else
            frame = std::move(presented);
        // The radiance is read into an image on the files' thread too.
        render::LinearReadback linear;
        if (plan.linear) linear = view_->linear();
        // The radiance at the probed pixel, beside the code the frame drew there.
        if (linear) probe_.readRadiance(linear, frame_);
        // The files are written on their own thread: the frames go on meanwhile.
        if (!plan.files.png.empty())
            shots_.write(plan.files.png, std::move(frame), plan.files.exr, std::move(linear));
        if (plan.uiShot) shots_.write(options_.screenshotUi, std::move(presented));
        shotCount_ += pendingShot_;
        pendingShot_ = false;
    }

    // dt is the time since the frame before began: the first frame has none.
    if (frame_ > 0) {
        const double ms = plan.dt * 1e3;
        if (frame_ >= 2) timedFrames_.push_back(ms);
        panel_.frameTime(ms, gpuTimes_);
        frameMs_.push_back(ms);
        if (frameMs_.size() > 60) frameMs_.pop_front();
        pace(ms);
        const double median = frameStats({frameMs_.begin(), frameMs_.end()}).median;
        glfwSetWindowTitle(window_.get(), view_->title(controls_, median).c_str());
        // A frame's time is known at the next one: the reload's frames end two after its first.
        if (reloadFrames_) {
            reloadSlowest_ = std::max(reloadSlowest_, ms);
            if (reloadFrames_->second >= 0 && frame_ >= reloadFrames_->second + 2) {
                char line[160];
                std::snprintf(line, sizeof line,
                              "the frames of save %d: slowest %.1f ms, the last 60 frames' "
                              "median %.1f ms",
                              reloadFrames_->first, reloadSlowest_, median);
                verbose(line);
                reloadFrames_.reset();
            }
        }
    }
    ++frame_;
}

void WindowLoop::pace(double ms) {
    if (!context_.cpu()) return;
    if (view_->buildingShading() || (check_ && (checkAfterDraw_ || check_->busy()))) {
        if (paceMs_ == 0 && !freeMs_.empty())
            paceMs_ = kPaceFactor * frameStats({freeMs_.begin(), freeMs_.end()}).median;
        pacedFrames_ += paceMs_ > 0;
        return;
    }
    if (paceMs_ > 0) {
        char line[160];
        std::snprintf(line, sizeof line,
                      "%d frame%s paced at %.1f ms, %g times the median, while the new shading "
                      "was built or checked",
                      pacedFrames_, pacedFrames_ == 1 ? "" : "s", paceMs_, kPaceFactor);
        verbose(line);
    } else {
        freeMs_.push_back(ms);
        if (freeMs_.size() > 60) freeMs_.pop_front();
    }
    paceMs_ = 0;
    pacedFrames_ = 0;
}

std::string WindowLoop::exitLine() {
    // Frames 2..N (the first compiles at first use); the last one ends here.
    if (options_.frames > 1)
        timedFrames_.push_back(
            std::chrono::duration<double, std::milli>(Clock::now() - last_).count());
    const FrameStats stats = timedFrames_.empty() ? FrameStats{} : frameStats(timedFrames_);
    char line[128];
    std::snprintf(line, sizeof line, "{\"frames\":%d,\"frame_ms\":{\"median\":%.4f,\"max\":%.4f}",
                  options_.frames, stats.median, stats.max);
    return line + probe_.exitField() + "}";
}

} // namespace halfway::app
