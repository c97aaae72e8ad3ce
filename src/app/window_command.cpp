// `halfway window`: the interactive demo. The live renderer draws each frame into a swapchain
// image that present::Presenter acquires and presents; the loop here reacts to input.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <deque>
#include <filesystem>
#include <optional>

#include "app/cli_options.h"
#include "app/commands.h"
#include "app/data_dir.h"
#include "app/frame_stats.h"
#include "app/output_paths.h"
#include "app/window/controls.h"
#include "app/window/split_view.h"
#include "app/window/surface.h"
#include "base/error.h"
#include "image/image.h"
#include "present/presenter.h"
#include "render/renderer.h"

namespace halfway::app {
namespace {

using Clock = std::chrono::steady_clock;
constexpr int kFramesInFlight = 2;

struct WindowArgs {
    std::string scene = (sceneDirectory() / "gamma_correction.json").string();
    RenderOptions options;
    int frames = 0; // 0: until closed
    std::string keys, resizeAt, screenshot;
    std::vector<std::string> split; // --split LEFT RIGHT
    bool screenshotExr = false, noVsync = false;
    double orbit = 0; // degrees per frame about the target (--orbit)
};

// "FRAME:WxH" for --resize-at.
struct ScriptedResize {
    int frame = -1, width = 0, height = 0;
};
ScriptedResize parseResize(const std::string& text) {
    ScriptedResize r;
    char tail = 0;
    if (!text.empty() &&
        (std::sscanf(text.c_str(), "%d:%dx%d%c", &r.frame, &r.width, &r.height, &tail) != 3 ||
         r.frame < 0 || r.width < 1 || r.height < 1))
        throwInput("--resize-at: \"" + text + "\" is not FRAME:WxH (e.g. 10:640x480)");
    return r;
}

// Input the GLFW callbacks collect between two polls.
struct Input {
    std::vector<int> pressed;
    double scroll = 0;
};

// Where a screenshot goes: FILE.png, plus FILE.exr when asked for or when FILE ends in .exr
// (then the PNG is FILE with .png); the extension in any case.
struct ShotFiles {
    std::filesystem::path png, exr;
};
ShotFiles shotFiles(const std::filesystem::path& file, bool exr) {
    const bool exrNamed = hasExtension(file, ".exr");
    std::filesystem::path base = file;
    if (exrNamed || hasExtension(file, ".png")) base.replace_extension();
    if (exrNamed) return {std::filesystem::path(base).concat(".png"), file};
    return {file, exr ? std::filesystem::path(base).concat(".exr") : std::filesystem::path()};
}

int runWindow(const WindowArgs& args) {
    if (args.frames < 0) throwInput("--frames: must be at least 0");
    const auto script = parseKeyScript(args.keys);
    const auto resize = parseResize(args.resizeAt);
    present::TestFaults faults = present::TestFaults::fromEnvironment(); // tests only (README)
    std::vector<NamedFile> shotOutputs;
    if (!args.screenshot.empty()) {
        checkExtension("--screenshot", args.screenshot, {".png", ".exr"});
        const ShotFiles files = shotFiles(args.screenshot, args.screenshotExr);
        shotOutputs.push_back({"--screenshot's PNG", files.png});
        if (!files.exr.empty()) shotOutputs.push_back({"--screenshot's EXR", files.exr});
    }
    if (!args.split.empty() && shotOutputs.size() > 1)
        throwInput("--screenshot: the EXR holds one setting's radiance; with --split give "
                   "FILE.png alone");
    // With --split, the window's controls are the left side's; the right side's go to the
    // split view.
    std::optional<SplitSides> sides;
    if (!args.split.empty()) sides = prepareSplit(args.scene, args.options, args.split);
    Prepared prepared = sides ? sides->prepared[0] : prepare(args.scene, args.options);
    checkOutputs(sceneInputs(prepared.scene), shotOutputs);

    GlfwSession glfw;
    Window window = createWindow(prepared.width, prepared.height, "halfway");
    vk::Context context =
        openDevice(args.options, prepared,
                   {.instanceExtensions = glfw.instanceExtensions(), .swapchain = true});
    Controls controls(std::move(prepared));

    Input input;
    glfwSetWindowUserPointer(window.get(), &input);
    glfwSetKeyCallback(window.get(), [](GLFWwindow* w, int key, int, int action, int) {
        if (action == GLFW_PRESS)
            static_cast<Input*>(glfwGetWindowUserPointer(w))->pressed.push_back(key);
    });
    glfwSetScrollCallback(window.get(), [](GLFWwindow* w, double, double y) {
        static_cast<Input*>(glfwGetWindowUserPointer(w))->scroll += y;
    });

    present::Presenter presenter(context, createSurface(context, window.get()), kFramesInFlight,
                                 !args.noVsync, std::move(faults));
    // Built once for the scene file: settings changes reuse its textures and pipelines.
    render::LiveRenderer renderer(context, controls.scene(), controls.uber(), kFramesInFlight, {},
                                  [&](const std::string& line) {
                                      if (args.options.verbose)
                                          std::fprintf(stderr, "halfway: window: %s\n",
                                                       line.c_str());
                                  });
    if (args.options.verbose) std::fprintf(stderr, "halfway: window: renderer built at frame 0\n");
    bool configured = false, rendererLinear = false;
    // V or --split: two live renderers over `renderer`'s scene resources draw instead of it.
    std::optional<SplitView> split;
    if (sides)
        split.emplace(context, renderer.sharedResources(), controls,
                      Controls(std::move(sides->prepared[1])), kFramesInFlight);
    bool splitToggled = false; // a split view's swapchain is UNORM: recreate it
    // Declared after what the frames in flight use, so destroyed before it: however the loop
    // ends (a throw from acquire, present or a PNG write included), the device is idle first.
    const present::IdleGuard idle{context.device};

    std::deque<double> frameMs;
    auto last = Clock::now();
    double lastX = 0, lastY = 0;
    bool looking = false;
    int shots = 0, scriptedUpTo = -1;
    bool pendingShot = false;        // P or F12 pressed, not yet saved
    std::vector<double> timedFrames; // frame times of frames 2..N, for the exit line
    for (int frame = 0; args.frames == 0 || frame < args.frames;) {
        glfwPollEvents();
        if (glfwWindowShouldClose(window.get())) break;
        const auto now = Clock::now();
        const double dt = std::chrono::duration<double>(now - last).count();
        last = now;

        Reaction r;
        std::vector<int> keys = std::move(input.pressed);
        input.pressed.clear();
        // Scripted keys are pressed once per frame number, though an iteration that presents
        // nothing (minimized, out of date) comes back to the same frame.
        if (frame > scriptedUpTo) {
            for (const auto& k : script)
                if (k.frame == frame) keys.push_back(k.key);
            scriptedUpTo = frame;
        }
        const bool rightHeld =
            glfwGetMouseButton(window.get(), GLFW_MOUSE_BUTTON_RIGHT) == GLFW_PRESS;
        for (int key : keys) {
            if (rightHeld && (key == GLFW_KEY_A || key == GLFW_KEY_D))
                continue;            // strafing, not attenuation or the difference view
            if (key == GLFW_KEY_V) { // split view on or off; the left half keeps these settings
                context.device.waitIdle();
                if (split)
                    split.reset();
                else
                    split.emplace(context, renderer.sharedResources(), controls, controls,
                                  kFramesInFlight);
                splitToggled = true;
                configured = false; // leaving the split view, the renderer takes the swapchain's
                continue;
            }
            Reaction k = split ? split->key(key, controls) : controls.key(key);
            r.rebuild |= k.rebuild;
            r.swapchain |= k.swapchain;
            pendingShot |= k.screenshot;
            r.quit |= k.quit;
        }
        if (r.quit) break;
        if (frame == resize.frame) glfwSetWindowSize(window.get(), resize.width, resize.height);

        // The LearnOpenGL camera: look while the right button is held, move with WASD meanwhile.
        double x = 0, y = 0;
        glfwGetCursorPos(window.get(), &x, &y);
        if (rightHeld) {
            if (looking) controls.look((x - lastX) * 0.1, (lastY - y) * 0.1);
            auto held = [&](int key) { return glfwGetKey(window.get(), key) == GLFW_PRESS; };
            const double step = controls.moveSpeed() * std::min(dt, 0.1);
            controls.move(step * (held(GLFW_KEY_W) - held(GLFW_KEY_S)),
                          step * (held(GLFW_KEY_D) - held(GLFW_KEY_A)));
        }
        looking = rightHeld;
        lastX = x;
        lastY = y;
        if (split) {
            int windowWidth = 0, windowHeight = 0, fbWidth = 0, fbHeight = 0;
            glfwGetWindowSize(window.get(), &windowWidth, &windowHeight);
            glfwGetFramebufferSize(window.get(), &fbWidth, &fbHeight);
            const double scale = double(fbWidth) / std::max(windowWidth, 1);
            split->pointer(x * scale, y * scale, {std::uint32_t(fbWidth), std::uint32_t(fbHeight)},
                           glfwGetMouseButton(window.get(), GLFW_MOUSE_BUTTON_LEFT) == GLFW_PRESS);
        }
        // The camera is per-frame data: looking, moving, zooming and orbiting rebuild nothing.
        controls.zoom(input.scroll);
        input.scroll = 0;
        if (args.orbit != 0) controls.orbit(args.orbit);

        int fbWidth = 0, fbHeight = 0;
        glfwGetFramebufferSize(window.get(), &fbWidth, &fbHeight);
        if (fbWidth == 0 || fbHeight == 0) { // minimized: nothing to present to
            glfwWaitEvents();
            continue;
        }
        const ::vk::Extent2D extent{std::uint32_t(fbWidth), std::uint32_t(fbHeight)};
        const bool lastFrame = args.frames != 0 && frame == args.frames - 1;
        const bool shot = pendingShot || (lastFrame && !args.screenshot.empty());
        const ShotFiles files = shotFiles(
            pendingShot ? std::filesystem::path("halfway-window-" + std::to_string(shots) + ".png")
                        : std::filesystem::path(args.screenshot),
            (args.screenshotExr || pendingShot) && !split);
        const bool wantLinear = shot && !files.exr.empty() && !split; // one setting's radiance

        // Only what changed is rebuilt: the swapchain for a new size or encoding, the targets
        // with it; new settings look their pipelines up in the renderer's scene resources.
        const bool swapchainNew =
            presenter.prepare(extent, !split && controls.output().gamma == scene::GammaMode::Srgb,
                              r.swapchain || splitToggled);
        splitToggled = false;
        if (split) {
            split->prepare(controls, presenter.format(), presenter.extent());
        } else if (!configured || swapchainNew || r.rebuild || wantLinear != rendererLinear) {
            // Said before: what the new settings build (--verbose) follows it.
            if (args.options.verbose)
                std::fprintf(stderr, "halfway: window: settings applied at frame %d\n", frame);
            // Without waiting: until what the new settings need is compiled in the background,
            // the frames keep drawing the settings before (a screenshot waits for it).
            const bool targetsNew = renderer.configure(controls.scene(),
                                                       {.extent = presenter.extent(),
                                                        .targetFormat = presenter.format(),
                                                        .output = controls.output(),
                                                        .readLinear = wantLinear},
                                                       /*wait=*/shot);
            if (args.options.verbose && targetsNew)
                std::fprintf(stderr, "halfway: window: targets built at frame %d\n", frame);
            configured = true;
            rendererLinear = wantLinear;
            for (const auto& next : controls.neighbours())
                renderer.prefetch(next.scene, next.output);
        }
        // A script ends on the settings it asked for, and a screenshot shows them.
        if (!split && (shot || lastFrame)) renderer.finish();

        const std::optional<present::Frame> f = presenter.begin(frame, shot);
        if (!f) continue; // out of date: the next pass recreates the swapchain
        if (split)
            split->record(f->cmd, f->target, f->after, f->slot, controls);
        else
            renderer.record(f->cmd, controls.scene(), f->slot, f->target, f->after);
        presenter.present(*f);

        if (shot) {
            image::writePng(files.png, presenter.screenshot());
            if (wantLinear) image::writeExr(files.exr, renderer.linear());
            std::fprintf(stderr, "halfway: saved %s%s%s\n", files.png.string().c_str(),
                         wantLinear ? " and " : "", wantLinear ? files.exr.string().c_str() : "");
            shots += pendingShot;
            pendingShot = false;
        }

        // dt is the time since the previous frame began: the previous frame's length.
        if (frame >= 2) timedFrames.push_back(dt * 1e3);
        frameMs.push_back(dt * 1e3);
        if (frameMs.size() > 60) frameMs.pop_front();
        const double median = frameStats({frameMs.begin(), frameMs.end()}).median;
        glfwSetWindowTitle(
            window.get(),
            (split ? split->title(controls, median) : controls.title(median)).c_str());
        ++frame;
    }
    context.device.waitIdle();
    if (args.frames > 0) {
        // Frames 2..N (the first compiles at first use); the last one ends here.
        if (args.frames > 1)
            timedFrames.push_back(
                std::chrono::duration<double, std::milli>(Clock::now() - last).count());
        const FrameStats stats = timedFrames.empty() ? FrameStats{} : frameStats(timedFrames);
        std::printf("{\"frames\":%d,\"frame_ms\":{\"median\":%.4f,\"max\":%.4f}}\n", args.frames,
                    stats.median, stats.max);
        std::fflush(stdout);
    }
    return validationExit(context);
}

} // namespace

void addWindowCommand(CLI::App& app, Action& action) {
    auto args = std::make_shared<WindowArgs>();
    CLI::App* command = app.add_subcommand(
        "window", "The interactive demo: a GLFW window presenting the renderer's frames");
    command->footer(controlsHelp());
    command->add_option("scene", args->scene, "Scene file (JSON) [scenes/gamma_correction.json]");
    addRenderOptions(*command, args->options);
    command->add_option("--frames", args->frames, "Quit after N frames [0: when closed]");
    command->add_option("--keys", args->keys,
                        "Press keys at given frames, e.g. \"b:10,g:20\" (a-z, 0-9, [, ], space, "
                        "tab, f12, esc)");
    command
        ->add_option("--split", args->split,
                     "Start in the split view: LEFT RIGHT, each NAME=VALUE,... of the render "
                     "options without their dashes (e.g. --split specular=phong "
                     "specular=blinn-phong,shininess=4)")
        ->expected(2);
    command->add_option("--resize-at", args->resizeAt,
                        "Resize the window at a frame, FRAME:WxH (e.g. 10:640x480)");
    command->add_option("--screenshot", args->screenshot,
                        "Save the last frame of --frames: FILE.png, or FILE.exr and its .png");
    command->add_flag("--screenshot-exr", args->screenshotExr,
                      "Also save the last frame's linear radiance as EXR next to the PNG");
    command->add_flag("--no-vsync", args->noVsync, "Present with IMMEDIATE or MAILBOX, not FIFO");
    command->add_option("--orbit", args->orbit,
                        "Turn the camera about its target by DEG degrees every frame (tests, "
                        "benchmarks); with --frames, prints {\"frames\":N,\"frame_ms\":{...}} "
                        "at exit");
    command->callback([args, &action] { action = [args] { return runWindow(*args); }; });
}

} // namespace halfway::app
