// `halfway window`: the interactive demo. The live renderer draws each frame into an image that
// a present::Presenter (a swapchain's, or shared memory on X11) presents; the loop here reacts
// to input.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <deque>
#include <filesystem>
#include <limits>
#include <optional>

#include "app/cli_options.h"
#include "app/commands.h"
#include "app/data_dir.h"
#include "app/frame_stats.h"
#include "app/output_paths.h"
#include "app/probe_report.h"
#include "app/split.h"
#include "app/window/controls.h"
#include "app/window/panel.h"
#include "app/window/split_view.h"
#include "app/window/surface.h"
#include "base/error.h"
#include "image/image.h"
#include "overlay/overlay.h"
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
    std::string keys, resizeAt, screenshot, screenshotUi, present = "auto";
    std::string ui = "on";          // the panel at start-up (F1 toggles it)
    std::vector<std::string> split; // --split LEFT RIGHT
    bool screenshotExr = false, noVsync = false;
    double orbit = 0;  // degrees per frame about the target (--orbit)
    std::string probe; // --probe X,Y: the pixel the probe pins from the start
};

// "FRAME:WxH[,FRAME:WxH...]" for --resize-at.
struct ScriptedResize {
    int frame = -1, width = 0, height = 0;
};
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

int windowWidth(GLFWwindow* window) {
    int width = 0, height = 0;
    glfwGetWindowSize(window, &width, &height);
    return width;
}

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
    report.rows.push_back({"reference code", std::to_string(p.code[0]) + " " +
                                                 std::to_string(p.code[1]) + " " +
                                                 std::to_string(p.code[2])});
    return report;
}

int runWindow(const WindowArgs& args) {
    if (args.frames < 0) throwInput("--frames: must be at least 0");
    const auto script = parseKeyScript(args.keys);
    const auto resize = parseResize(args.resizeAt);
    present::TestFaults faults = present::TestFaults::fromEnvironment(); // tests only (window.md)
    const auto presentPath = parsePresentPath(args.present);
    if (!presentPath)
        throwInput("--present: unknown value \"" + args.present +
                   "\" (expected auto, swapchain, shm)");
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
    if (!args.screenshotUi.empty()) {
        checkExtension("--screenshot-ui", args.screenshotUi, {".png"});
        shotOutputs.push_back({"--screenshot-ui's PNG", args.screenshotUi});
    }
    if (args.ui != "on" && args.ui != "off")
        throwInput("--ui: unknown value \"" + args.ui + "\" (expected on, off)");
    // With --split, the window's controls are the left side's; the right side's go to the
    // split view.
    std::optional<SplitSides> sides;
    if (!args.split.empty()) sides = prepareSplit(args.scene, args.options, args.split);
    Prepared prepared = sides ? sides->prepared[0] : prepare(args.scene, args.options);
    checkOutputs(sceneInputs(prepared.scene), shotOutputs);

    GlfwSession glfw;
    Window window = createWindow(prepared.width, prepared.height, "halfway");
    vk::Context context = openDevice(args.options, prepared,
                                     {.instanceExtensions = glfw.instanceExtensions(),
                                      .swapchain = true,
                                      .hostMemoryImport = true});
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
    // After the window's callbacks: ImGui's chain to them. A scripted run ignores the pointer.
    Panel panel(window.get(), args.ui == "on", args.frames > 0);
    // The pixel probe: pinned by --probe or a click, else the pixel under the pointer (not in a
    // scripted run). It is the reference's, in double, recomputed only when the pixel, the
    // settings or the camera change, and at most every 0.25 s while it follows the pointer.
    ProbeReport probe;
    std::optional<Pixel> pinned;
    if (!args.probe.empty()) {
        pinned = parsePixel(args.probe, "--probe");
        checkPixel(*pinned, "--probe", args.probe, controls.width(), controls.height());
    }
    std::optional<reference::PixelProbe> probed;
    std::string probedKey;
    auto lastProbeTime = Clock::now();
    std::optional<DevicePixel> probedDevice;

    const auto verboseLine = [&](const std::string& line) {
        if (args.options.verbose) std::fprintf(stderr, "halfway: window: %s\n", line.c_str());
    };
    const std::unique_ptr<present::Presenter> presenterOwned =
        createPresenter(context, window.get(),
                        {.path = *presentPath,
                         .framesInFlight = kFramesInFlight,
                         .vsync = !args.noVsync,
                         .faults = std::move(faults),
                         .log = verboseLine});
    present::Presenter& presenter = *presenterOwned;
    // Built once for the scene file: settings changes reuse its textures and pipelines (a
    // shader change too: the other shader's renderer draws over the same resources).
    int frame = 0;
    std::optional<render::LiveRenderer> renderer;
    renderer.emplace(context, controls.scene(), controls.uber(), kFramesInFlight,
                     render::ModuleSource{}, [&](const std::string& line) {
                         panel.log(frame, line);
                         verboseLine(line);
                     });
    bool rendererUber = controls.uber();
    overlay::Overlay overlay(context, kFramesInFlight);
    if (args.options.verbose) std::fprintf(stderr, "halfway: window: renderer built at frame 0\n");
    bool configured = false, rendererLinear = false;
    // V or --split: two live renderers over `renderer`'s scene resources draw instead of it.
    std::optional<SplitView> split;
    if (sides)
        split.emplace(context, renderer->sharedResources(), controls,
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
    while (args.frames == 0 || frame < args.frames) {
        glfwPollEvents();
        if (glfwWindowShouldClose(window.get())) break;
        const auto now = Clock::now();
        const double dt = std::chrono::duration<double>(now - last).count();
        last = now;

        Reaction r;
        // The keys typed while the panel edits a value are the panel's; scripted keys are not.
        std::vector<int> keys;
        if (!panel.wantsKeyboard()) keys = std::move(input.pressed);
        input.pressed.clear();
        // Scripted keys are pressed once per frame number, though an iteration that presents
        // nothing (minimized, out of date) comes back to the same frame.
        if (frame > scriptedUpTo) {
            for (const auto& k : script)
                if (k.frame == frame) keys.push_back(k.key);
            scriptedUpTo = frame;
        }
        const bool rightHeld =
            !panel.wantsMouse() &&
            glfwGetMouseButton(window.get(), GLFW_MOUSE_BUTTON_RIGHT) == GLFW_PRESS;
        for (int key : keys) {
            if (key == GLFW_KEY_F1) {
                panel.toggle();
                continue;
            }
            if (rightHeld && (key == GLFW_KEY_A || key == GLFW_KEY_D))
                continue;            // strafing, not attenuation or the difference view
            if (key == GLFW_KEY_V) { // split view on or off; the left half keeps these settings
                context.device.waitIdle();
                if (split)
                    split.reset();
                else
                    split.emplace(context, renderer->sharedResources(), controls, controls,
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
        for (const ScriptedResize& to : resize)
            if (frame == to.frame) glfwSetWindowSize(window.get(), to.width, to.height);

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
        if (split && !panel.wantsMouse()) {
            int windowWidth = 0, windowHeight = 0, fbWidth = 0, fbHeight = 0;
            glfwGetWindowSize(window.get(), &windowWidth, &windowHeight);
            glfwGetFramebufferSize(window.get(), &fbWidth, &fbHeight);
            const double scale = double(fbWidth) / std::max(windowWidth, 1);
            split->pointer(x * scale, y * scale, {std::uint32_t(fbWidth), std::uint32_t(fbHeight)},
                           glfwGetMouseButton(window.get(), GLFW_MOUSE_BUTTON_LEFT) == GLFW_PRESS);
        }
        // The camera is per-frame data: looking, moving, zooming and orbiting rebuild nothing.
        if (!panel.wantsMouse()) controls.zoom(input.scroll);
        input.scroll = 0;
        if (args.orbit != 0) controls.orbit(args.orbit);

        int fbWidth = 0, fbHeight = 0;
        glfwGetFramebufferSize(window.get(), &fbWidth, &fbHeight);
        if (fbWidth == 0 || fbHeight == 0) { // minimized: nothing to present to
            glfwWaitEvents();
            continue;
        }
        const ::vk::Extent2D extent{std::uint32_t(fbWidth), std::uint32_t(fbHeight)};
        if (!split && !panel.wantsMouse() && args.frames == 0 &&
            glfwGetMouseButton(window.get(), GLFW_MOUSE_BUTTON_LEFT) == GLFW_PRESS)
            pinned = Pixel{(long long)(x * fbWidth / std::max(windowWidth(window.get()), 1)),
                           (long long)(y * fbWidth / std::max(windowWidth(window.get()), 1))};
        std::optional<Pixel> at = pinned;
        if (!at && args.frames == 0 && !panel.wantsMouse() && x >= 0 && y >= 0)
            at = Pixel{(long long)(x * fbWidth / std::max(windowWidth(window.get()), 1)),
                       (long long)(y * fbWidth / std::max(windowWidth(window.get()), 1))};
        if (at && at->x < fbWidth && at->y < fbHeight && !split) {
            const scene::Camera& c = controls.scene().camera;
            char camera[160];
            std::snprintf(camera, sizeof camera, "%d,%d %dx%d %.9g,%.9g,%.9g %.9g,%.9g,%.9g %.9g",
                          int(at->x), int(at->y), fbWidth, fbHeight, c.position.x, c.position.y,
                          c.position.z, c.target.x, c.target.y, c.target.z, c.fovY);
            const std::string key = std::string(camera) + controls.describe();
            const bool due =
                pinned || Clock::now() - lastProbeTime > std::chrono::milliseconds(250);
            if (key != probedKey && due) {
                probed = reference::probePixel(
                    controls.sceneWithEveryLight(),
                    {.width = fbWidth, .height = fbHeight, .output = controls.output()}, int(at->x),
                    int(at->y), controls.lightsOn());
                probedKey = key;
                lastProbeTime = Clock::now();
                probe = probeReport(*probed, pinned.has_value(),
                                    probed->object ? controls.sceneWithEveryLight()
                                                         .objects[std::size_t(*probed->object)]
                                                         .material.specular.shininess
                                                   : 1.0);
            }
        }
        // The panel's widgets change the settings as keys do, before this frame is configured.
        const Reaction edited =
            panel.build(controls, split ? &*split : nullptr, fbWidth, fbHeight, probe);
        r.rebuild |= edited.rebuild;
        r.swapchain |= edited.swapchain;
        const bool lastFrame = args.frames != 0 && frame == args.frames - 1;
        const bool lastShot = lastFrame && !args.screenshot.empty();
        const bool uiShot = lastFrame && !args.screenshotUi.empty();
        const bool shot = pendingShot || lastShot || uiShot;
        const ShotFiles files =
            pendingShot || lastShot
                ? shotFiles(pendingShot ? std::filesystem::path("halfway-window-" +
                                                                std::to_string(shots) + ".png")
                                        : std::filesystem::path(args.screenshot),
                            (args.screenshotExr || pendingShot) && !split)
                : ShotFiles{};
        const bool wantLinear = shot && !files.exr.empty() && !split; // one setting's radiance

        // Only what changed is rebuilt: the swapchain for a new size or encoding, the targets
        // with it; new settings look their pipelines up in the renderer's scene resources.
        const bool swapchainNew = presenter.prepare(
            extent, !split && scene::implies(controls.output().gamma).srgbAttachment,
            r.swapchain || splitToggled);
        splitToggled = false;
        overlay.prepare(presenter.format(), presenter.extent());
        if (!split && controls.uber() != rendererUber) {
            context.device.waitIdle(); // the frames in flight use the old renderer
            const auto resources = renderer->sharedResources();
            renderer.emplace(context, resources, controls.uber(), kFramesInFlight);
            rendererUber = controls.uber();
            configured = false;
        }
        if (split) {
            split->prepare(controls, presenter.format(), presenter.extent());
        } else if (!configured || swapchainNew || r.rebuild || wantLinear != rendererLinear) {
            // Said before: what the new settings build (--verbose) follows it.
            if (args.options.verbose)
                std::fprintf(stderr, "halfway: window: settings applied at frame %d\n", frame);
            const auto start = Clock::now();
            // Without waiting: until what the new settings need is compiled in the background,
            // the frames keep drawing the settings before (a screenshot waits for it).
            const bool targetsNew = renderer->configure(controls.scene(),
                                                        {.extent = presenter.extent(),
                                                         .targetFormat = presenter.format(),
                                                         .output = controls.output(),
                                                         .readLinear = wantLinear},
                                                        /*wait=*/shot);
            if (args.options.verbose && targetsNew)
                std::fprintf(stderr, "halfway: window: targets built at frame %d\n", frame);
            char took[96];
            std::snprintf(took, sizeof took, "settings applied%s in %.1f ms",
                          targetsNew ? ", targets built," : "",
                          std::chrono::duration<double, std::milli>(Clock::now() - start).count());
            panel.log(frame, took);
            configured = true;
            rendererLinear = wantLinear;
            for (const auto& next : controls.neighbours())
                renderer->prefetch(next.scene, next.output);
        }
        // A script ends on the settings it asked for, and a screenshot shows them.
        if (!split && (shot || lastFrame)) renderer->finish();

        const std::optional<present::Frame> f = presenter.begin(frame, shot);
        if (!f) continue; // out of date: the next pass recreates the swapchain
        // With the panel, the frame stays a colour attachment for the overlay, which leaves
        // the image where the presenter wants it.
        const bool overlaid = panel.visible();
        const vk::ImageState drawn = overlaid ? vk::ImageState::ColorAttachment : f->after;
        if (split)
            split->record(f->cmd, f->target, drawn, f->slot, controls);
        else
            renderer->record(f->cmd, controls.scene(), f->slot, f->target, drawn);
        // A screenshot's frame is copied before the panel is drawn over it: the presenter's
        // copy of the presented image is then the frame with the panel (--screenshot-ui).
        if (overlaid)
            overlay.record(f->cmd, {f->target.image, presenter.extent(), presenter.format()}, drawn,
                           f->after, shot);
        presenter.present(*f);

        if (shot) {
            const image::Image8 presented = presenter.screenshot();
            if (!files.png.empty()) {
                image::writePng(files.png, overlaid ? overlay.copied() : presented);
                if (wantLinear) image::writeExr(files.exr, renderer->linear());
                std::fprintf(stderr, "halfway: saved %s%s%s\n", files.png.string().c_str(),
                             wantLinear ? " and " : "",
                             wantLinear ? files.exr.string().c_str() : "");
            }
            if (pinned && probed && !split) {
                // What the device drew at the probed pixel, before the panel.
                const image::Image8& codes = overlaid ? overlay.copied() : presented;
                const std::size_t p = 4 * (std::size_t(probed->y) * codes.width + probed->x);
                DevicePixel d;
                for (int c = 0; c < 3; ++c) {
                    d.code[c] = codes.rgba.at(p + c);
                    d.radiance[c] = std::numeric_limits<double>::quiet_NaN(); // not read back
                }
                if (wantLinear) {
                    const image::ImageF linear = renderer->linear();
                    for (int c = 0; c < 3; ++c)
                        d.radiance[c] = linear.rgba.at(p + c);
                }
                probedDevice = d;
            }
            if (uiShot) {
                image::writePng(args.screenshotUi, presented);
                std::fprintf(stderr, "halfway: saved %s\n", args.screenshotUi.c_str());
            }
            shots += pendingShot;
            pendingShot = false;
        }

        // dt is the time since the previous frame began: the previous frame's length.
        if (frame >= 2) timedFrames.push_back(dt * 1e3);
        panel.frameTime(dt * 1e3);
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
        std::string probeField;
        if (pinned && probed) probeField = ",\"probe\":" + probeJson(*probed, probedDevice).dump();
        std::printf("{\"frames\":%d,\"frame_ms\":{\"median\":%.4f,\"max\":%.4f}%s}\n", args.frames,
                    stats.median, stats.max, probeField.c_str());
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
                        "tab, f1, f12, esc)");
    command
        ->add_option("--split", args->split,
                     "Start in the split view: LEFT RIGHT, each NAME=VALUE,... of the render "
                     "options without their dashes (e.g. --split specular=phong "
                     "specular=blinn-phong,shininess=4)")
        ->expected(2);
    command->add_option("--resize-at", args->resizeAt,
                        "Resize the window at frames, FRAME:WxH[,...] (e.g. 10:640x480)");
    command->add_option("--screenshot", args->screenshot,
                        "Save the last frame of --frames: FILE.png, or FILE.exr and its .png");
    command->add_flag("--screenshot-exr", args->screenshotExr,
                      "Also save the last frame's linear radiance as EXR next to the PNG");
    command->add_option("--screenshot-ui", args->screenshotUi,
                        "Save the last frame of --frames with the panel drawn over it: FILE.png "
                        "(--screenshot never shows the panel)");
    command->add_option("--ui", args->ui, "The panel at start-up, on|off (F1 toggles it) [on]");
    command->add_flag("--no-vsync", args->noVsync,
                      "Present with IMMEDIATE or MAILBOX, not FIFO (shm: without waiting for "
                      "the server to show each frame)");
    command->add_option("--present", args->present,
                        "How frames reach the window: auto|swapchain|shm [auto: shm for a CPU "
                        "device on X11, else swapchain]");
    command->add_option("--probe", args->probe,
                        "X,Y: pin the pixel probe there (row 0 at the top); with --frames the "
                        "exit line gains \"probe\": {...}, as `halfway probe --json` prints it");
    command->add_option("--orbit", args->orbit,
                        "Turn the camera about its target by DEG degrees every frame (tests, "
                        "benchmarks); with --frames, prints {\"frames\":N,\"frame_ms\":{...}} "
                        "at exit");
    command->callback([args, &action] { action = [args] { return runWindow(*args); }; });
}

} // namespace halfway::app
