// `halfway window`: the interactive demo. The command line checked here; the frame loop
// (window/window_loop.h) draws each frame into an image that a present::Presenter (a
// swapchain's, or shared memory on X11) presents, with the panel over it.
#include <cstdio>
#include <filesystem>
#include <optional>

#include "app/cli_options.h"
#include "app/commands.h"
#include "app/data_dir.h"
#include "app/exercise/exercises.h"
#include "app/output_paths.h"
#include "app/split.h"
#include "app/window/controls.h"
#include "app/window/surface.h"
#include "app/window/test_faults.h"
#include "app/window/window_loop.h"
#include "base/error.h"

namespace halfway::app {
namespace {

struct WindowArgs {
    std::string scene;    // empty: scenes/gamma_correction.json, or the exercise's
    std::string exercise; // --exercise NAME
    RenderOptions options;
    int frames = 0; // 0: until closed
    std::string keys, resizeAt, screenshot, screenshotUi, present = "auto";
    std::string ui = "on";          // the panel at start-up (F1 toggles it)
    std::string cacheWarmer = "on"; // a CPU device's second device (app/window/cache_warmer.h)
    std::vector<std::string> split; // --split LEFT RIGHT
    bool screenshotExr = false, noVsync = false;
    double orbit = 0;  // degrees per frame about the target (--orbit)
    std::string probe; // --probe X,Y: the pixel the probe pins from the start
    // --test-faults, hidden: the faults the window's tests inject (docs/testing.md).
    std::string testFaults;
    // --test-panel-text, hidden: where the last frame's panel is written as text, for tests.
    std::string testPanelText;
};

// --exercise: the exercise's scene and settings, the learner's file (--fragment, else NAME.fs
// here, as `exercise start` writes it); the window's own options (size, device, timeout) stay.
WindowArgs withExercise(WindowArgs args, const exercise::Exercise& e) {
    if (!args.scene.empty())
        throwInput("--exercise " + e.name + ": the exercise's scene is drawn (" + e.scene +
                   "); leave SCENE.json out");
    if (!args.split.empty()) throwInput("--exercise: V shows the split view; leave --split out");
    const RenderOptions given = args.options;
    args.scene = (sceneDirectory() / e.scene).string();
    args.options = e.settings;
    args.options.view.reset(); // the learner's shader draws what the view shows
    args.options.width = given.width;
    args.options.height = given.height;
    args.options.device = given.device;
    args.options.verbose = given.verbose;
    args.options.timeout = given.timeout;
    args.options.vertex = given.vertex;
    args.options.fragment = given.fragment.value_or(e.name + ".fs");
    std::error_code ec;
    if (!std::filesystem::exists(*args.options.fragment, ec))
        throwInput(*args.options.fragment + ": no such file (`halfway exercise start " + e.name +
                   "` writes it)");
    return args;
}

// An option that is on or off: anything else is a usage error.
bool onOrOff(const std::string& option, const std::string& value) {
    if (value != "on" && value != "off")
        throwInput(option + ": unknown value \"" + value + "\" (expected on, off)");
    return value == "on";
}

int runWindow(WindowArgs args) {
    const exercise::Exercise* ex = nullptr;
    if (!args.exercise.empty()) {
        ex = &exercise::find(args.exercise);
        args = withExercise(std::move(args), *ex);
    }
    if (args.scene.empty()) args.scene = (sceneDirectory() / "gamma_correction.json").string();
    if (args.frames < 0) throwInput("--frames: must be at least 0");
    LoopOptions loop{.frames = args.frames,
                     .script = parseKeyScript(args.keys),
                     .resizes = parseResize(args.resizeAt),
                     .screenshot = args.screenshot,
                     .screenshotUi = args.screenshotUi,
                     .screenshotExr = args.screenshotExr,
                     .ui = onOrOff("--ui", args.ui),
                     .probe = args.probe,
                     .orbit = args.orbit,
                     .vsync = !args.noVsync};
    loop.faults = parseTestFaults(args.testFaults);
    loop.panelText = args.testPanelText;
    loop.exercise = ex;
    loop.cacheWarmer = onOrOff("--cache-warmer", args.cacheWarmer);
    const auto presentPath = parsePresentPath(args.present);
    if (!presentPath)
        throwInput("--present: unknown value \"" + args.present +
                   "\" (expected auto, swapchain, shm)");
    loop.present = *presentPath;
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
    // With --split, the window's controls are the left side's; the right side's go to the
    // split view.
    std::optional<SplitSides> sides;
    if (!args.split.empty()) sides = prepareSplit(args.scene, args.options, args.split);
    Prepared prepared = sides ? sides->prepared[0] : prepare(args.scene, args.options);
    checkOutputs(sceneInputs(prepared.scene), shotOutputs);

    WindowLoop window(loop, args.options, std::move(prepared),
                      sides ? std::optional(std::move(sides->prepared[1])) : std::nullopt);
    window.run();
    if (args.frames > 0) {
        std::printf("%s\n", window.exitLine().c_str());
        std::fflush(stdout);
    }
    // The window's other devices: the cache warmer's and the exercise check's.
    for (const auto& [messages, device] :
         {std::pair{window.warmerValidationMessages(), "cache warmer's"},
          std::pair{window.checkValidationMessages(), "exercise check's"}})
        if (messages > 0) {
            std::fprintf(stderr,
                         "halfway: the validation layer reported %d message%s on the %s device\n",
                         messages, messages == 1 ? "" : "s", device);
            return int(ExitCode::Internal);
        }
    return validationExit(window.context());
}

} // namespace

void addWindowCommand(CLI::App& app, Action& action) {
    auto args = std::make_shared<WindowArgs>();
    CLI::App* command = app.add_subcommand(
        "window", "The interactive demo: a GLFW window presenting the renderer's frames");
    command->footer(controlsHelp());
    command->add_option("scene", args->scene, "Scene file (JSON) [scenes/gamma_correction.json]");
    addRenderOptions(*command, args->options);
    addShaderOptions(*command, args->options);
    command->add_option("--exercise", args->exercise,
                        "Draw an exercise's scene and settings with your shader (--fragment, "
                        "else NAME.fs here), checked after every save (docs/exercises.md)");
    command->add_option("--frames", args->frames, "Quit after N frames [0: when closed]");
    command->add_option("--keys", args->keys,
                        "Press keys at given frames, e.g. \"b:10,g:20\" (" + scriptNames() + ")");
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
    command->add_option("--cache-warmer", args->cacheWarmer,
                        "On a CPU device (lavapipe), draw what a key press away needs, what a "
                        "key asked for and a saved --fragment, once on devices of their own, so "
                        "that the window's first frame of it finds the code in Mesa's shader "
                        "cache, on|off [on]");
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
    // In no group: hidden from --help.
    command->add_option("--test-faults", args->testFaults, "")->group("");
    command->add_option("--test-panel-text", args->testPanelText, "")->group("");
    command->callback([args, &action] { action = [args] { return runWindow(*args); }; });
}

} // namespace halfway::app
