// The window's frame loop: input, update, record, overlay, deliver.
#include "app/window/window_loop.h"

#include <algorithm>
#include <cstdio>

#include "app/frame_stats.h"
#include "app/output_paths.h"
#include "base/error.h"
#include "image/image.h"

namespace halfway::app {
namespace {

constexpr int kFramesInFlight = 2;

int windowWidth(GLFWwindow* window) {
    int width = 0, height = 0;
    glfwGetWindowSize(window, &width, &height);
    return width;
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
      probe_(options.probe, controls_.width(), controls_.height()),
      presenter_(createPresenter(context_, window_.get(),
                                 {.path = options.present,
                                  .framesInFlight = kFramesInFlight,
                                  .vsync = options.vsync,
                                  .faults = options.faults,
                                  .log = [this](const std::string& line) { verbose(line); }})),
      renderer_(std::in_place, context_, controls_.scene(), controls_.shading(), kFramesInFlight,
                render::ModuleSource{},
                [this](const std::string& line) {
                    panel_.log(frame_, line);
                    verbose(line);
                }),
      rendererShader_(controls_.shader()),
      overlay_(context_, kFramesInFlight), idle_{context_.device} {
    if (verbose_) std::fprintf(stderr, "halfway: window: renderer built at frame 0\n");
    if (right)
        split_.emplace(context_, renderer_->sharedResources(), controls_,
                       Controls(std::move(*right)), kFramesInFlight);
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
}

std::optional<WindowLoop::FrameInput> WindowLoop::input() {
    glfwPollEvents();
    if (glfwWindowShouldClose(window_.get())) return std::nullopt;
    FrameInput in;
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
    if (split_ && in.pointerFree) {
        int windowW = 0, windowH = 0, fbWidth = 0, fbHeight = 0;
        glfwGetWindowSize(window_.get(), &windowW, &windowH);
        glfwGetFramebufferSize(window_.get(), &fbWidth, &fbHeight);
        const double scale = double(fbWidth) / std::max(windowW, 1);
        split_->pointer(in.x * scale, in.y * scale,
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
    for (int key : keys) {
        if (key == GLFW_KEY_F1) {
            panel_.toggle();
            continue;
        }
        if (rightHeld && (key == GLFW_KEY_A || key == GLFW_KEY_D))
            continue;            // strafing, not attenuation or the difference view
        if (key == GLFW_KEY_V) { // split view on or off; the left half keeps these settings
            context_.device.waitIdle();
            if (split_)
                split_.reset();
            else
                split_.emplace(context_, renderer_->sharedResources(), controls_, controls_,
                               kFramesInFlight);
            splitToggled_ = true;
            configured_ = false; // leaving the split view, the renderer takes the swapchain's
            continue;
        }
        const Reaction k = split_ ? split_->key(key, controls_) : controls_.key(key);
        r.rebuild |= k.rebuild;
        r.swapchain |= k.swapchain;
        pendingShot_ |= k.screenshot;
        r.quit |= k.quit;
    }
    return !r.quit;
}

std::optional<WindowLoop::FramePlan> WindowLoop::update(const FrameInput& in) {
    int fbWidth = 0, fbHeight = 0;
    glfwGetFramebufferSize(window_.get(), &fbWidth, &fbHeight);
    if (fbWidth == 0 || fbHeight == 0) {
        glfwWaitEvents();
        return std::nullopt;
    }
    // The probe follows the pointer, and a click pins it, outside scripted runs only.
    const bool pointerProbes = in.pointerFree && options_.frames == 0;
    const int windowW = std::max(windowWidth(window_.get()), 1);
    const Pixel under{(long long)(in.x * fbWidth / windowW), (long long)(in.y * fbWidth / windowW)};
    if (!split_ && pointerProbes &&
        glfwGetMouseButton(window_.get(), GLFW_MOUSE_BUTTON_LEFT) == GLFW_PRESS)
        probe_.pin(under);
    if (!split_)
        probe_.update(controls_,
                      pointerProbes && in.x >= 0 && in.y >= 0 ? std::optional(under) : std::nullopt,
                      fbWidth, fbHeight);
    // The panel's widgets change the settings as keys do, before this frame is configured.
    Reaction r = in.reaction;
    const Reaction edited =
        panel_.build(controls_, split_ ? &*split_ : nullptr, fbWidth, fbHeight,
                     split_ ? ProbeReport{} : probe_.report()); // the probe is off in a split
    r.rebuild |= edited.rebuild;
    r.swapchain |= edited.swapchain;

    FramePlan plan{.dt = in.dt};
    plan.lastFrame = options_.frames != 0 && frame_ == options_.frames - 1;
    const bool lastShot = plan.lastFrame && !options_.screenshot.empty();
    plan.uiShot = plan.lastFrame && !options_.screenshotUi.empty();
    plan.shot = pendingShot_ || lastShot || plan.uiShot;
    if (pendingShot_ || lastShot)
        plan.files = shotFiles(pendingShot_ ? std::filesystem::path("halfway-window-" +
                                                                    std::to_string(shots_) + ".png")
                                            : std::filesystem::path(options_.screenshot),
                               (options_.screenshotExr || pendingShot_) && !split_);
    plan.linear = plan.shot && !plan.files.exr.empty() && !split_; // one setting's radiance

    // Only what changed is rebuilt: the swapchain for a new size or encoding, the targets with
    // it; new settings look their pipelines up in the renderer's scene resources.
    const bool swapchainNew =
        presenter_->prepare({std::uint32_t(fbWidth), std::uint32_t(fbHeight)},
                            !split_ && scene::implies(controls_.output().gamma).srgbAttachment,
                            r.swapchain || splitToggled_);
    splitToggled_ = false;
    overlay_.prepare(presenter_->format(), presenter_->extent());
    if (!split_ && controls_.shader() != rendererShader_) {
        context_.device.waitIdle(); // the frames in flight use the old renderer
        const auto resources = renderer_->sharedResources();
        renderer_.emplace(context_, resources, controls_.shading(), kFramesInFlight);
        computePrepared_ = false; // the spare targets were the old renderer's
        rendererShader_ = controls_.shader();
        configured_ = false;
    }
    if (split_)
        split_->prepare(controls_, presenter_->format(), presenter_->extent());
    else if (!configured_ || swapchainNew || r.rebuild || plan.linear != rendererLinear_)
        configure(plan);
    if (!split_ && prefetchFrom_ && frame_ >= *prefetchFrom_ && renderer_->current()) {
        for (const auto& next : controls_.neighbours())
            renderer_->prefetch(next.scene, next.output);
        prefetchFrom_.reset();
    }
    // A screenshot shows the settings asked for, compiled now if they are not yet; a script's
    // last frame without one draws what is ready, as every frame does.
    if (!split_ && plan.shot) renderer_->finish();
    return plan;
}

void WindowLoop::configure(const FramePlan& plan) {
    // Said before: what the new settings build (--verbose) follows it.
    if (verbose_) std::fprintf(stderr, "halfway: window: settings applied at frame %d\n", frame_);
    const auto start = Clock::now();
    // Without waiting: until what the new settings need is compiled in the background, the
    // frames keep drawing the settings before (a screenshot waits for it).
    const bool targetsNew =
        renderer_->configure(controls_.scene(),
                             {.extent = presenter_->extent(),
                              .targetFormat = presenter_->format(),
                              .eitherEncoding = presenter_->viewsEitherEncoding(),
                              .output = controls_.output(),
                              .readLinear = plan.linear},
                             /*wait=*/plan.shot);
    if (verbose_ && targetsNew)
        std::fprintf(stderr, "halfway: window: targets built at frame %d\n", frame_);
    char took[96];
    std::snprintf(took, sizeof took, "settings applied%s in %.1f ms",
                  targetsNew ? ", targets built," : "",
                  std::chrono::duration<double, std::milli>(Clock::now() - start).count());
    panel_.log(frame_, took);
    configured_ = true;
    rendererLinear_ = plan.linear;
    // Compute's targets and pass, ready beside these from the first frame, which builds targets
    // anyway: its first dispatch never falls in a frame after a key. (After a resize, the
    // targets of the mode one G away are built ahead as for any key.)
    if (!computePrepared_) {
        computePrepared_ = true;
        const auto compute = controls_.withGamma(scene::GammaMode::Compute);
        // A device that cannot build them says so when G reaches compute, not before.
        if (controls_.output().gamma != scene::GammaMode::Compute) {
            try {
                renderer_->prepare(compute.scene, compute.output);
            } catch (const Error& e) {
                verbose(std::string("compute's targets not prepared: ") + e.what());
            }
        }
    }
    // The textures a key press away reads are uploaded now, with the settings' own; the
    // compiles wait (prefetchFrom_).
    for (const auto& next : controls_.neighbours())
        renderer_->prefetchTextures(next.output);
    prefetchFrom_ = frame_ + 2;
}

std::optional<present::Frame> WindowLoop::record(const FramePlan& plan) {
    std::optional<present::Frame> f = presenter_->begin(frame_, plan.shot);
    if (!f) return f;
    // begin() waited for the slot's last frame: its pass times can be read.
    gpuTimes_ = split_ ? std::nullopt : renderer_->gpuTimes(f->slot);
    renderer_->setTiming(panel_.visible()); // only the panel shows the GPU times
    // With the panel, the frame stays a colour attachment for the overlay, which leaves the
    // image where the presenter wants it.
    const vk::ImageState drawn = panel_.visible() ? vk::ImageState::ColorAttachment : f->after;
    if (split_)
        split_->record(f->cmd, f->target, drawn, f->slot, controls_);
    else
        renderer_->record(f->cmd, controls_.scene(), f->slot, f->target, drawn);
    return f;
}

void WindowLoop::overlay(const FramePlan& plan, const present::Frame& f) {
    if (!panel_.visible()) return;
    // A screenshot's frame is copied before the panel is drawn over it: the presenter's copy of
    // the presented image is then the frame with the panel (--screenshot-ui).
    overlay_.record(f.cmd, {f.target.image, presenter_->extent(), presenter_->format()},
                    vk::ImageState::ColorAttachment, f.after, plan.shot);
}

void WindowLoop::deliver(const FramePlan& plan, const present::Frame& f) {
    presenter_->present(f);
    if (plan.shot) {
        const bool overlaid = panel_.visible();
        const image::Image8 presented = presenter_->screenshot();
        // The frame before the panel.
        const image::Image8& frame = overlaid ? overlay_.copied() : presented;
        if (!plan.files.png.empty()) {
            image::writePng(plan.files.png, frame);
            if (plan.linear) image::writeExr(plan.files.exr, renderer_->linear());
            std::fprintf(stderr, "halfway: saved %s%s%s\n", plan.files.png.string().c_str(),
                         plan.linear ? " and " : "",
                         plan.linear ? plan.files.exr.string().c_str() : "");
        }
        if (!split_) {
            // What the device drew at the probed pixel, before the panel.
            const std::optional<image::ImageF> linear =
                plan.linear && probe_.pinned() ? std::optional(renderer_->linear()) : std::nullopt;
            probe_.readDevice(frame, linear ? &*linear : nullptr);
        }
        if (plan.uiShot) {
            image::writePng(options_.screenshotUi, presented);
            std::fprintf(stderr, "halfway: saved %s\n", options_.screenshotUi.c_str());
        }
        shots_ += pendingShot_;
        pendingShot_ = false;
    }

    // dt is the time since the frame before began: the first frame has none.
    if (frame_ > 0) {
        const double ms = plan.dt * 1e3;
        if (frame_ >= 2) timedFrames_.push_back(ms);
        panel_.frameTime(ms, gpuTimes_);
        frameMs_.push_back(ms);
        if (frameMs_.size() > 60) frameMs_.pop_front();
        const double median = frameStats({frameMs_.begin(), frameMs_.end()}).median;
        glfwSetWindowTitle(
            window_.get(),
            (split_ ? split_->title(controls_, median) : controls_.title(median)).c_str());
    }
    ++frame_;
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
