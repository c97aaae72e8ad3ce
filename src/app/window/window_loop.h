// The window's frame loop. Each frame is input → update → record → overlay → deliver, over the
// view shown (window_view.h: the single or the split view, V swaps them), and the panel is the
// seam: it takes the input it wants before the keys and the camera see any, its widgets change
// the settings in the update, and it is drawn over the recorded frame.
#pragma once

#include <chrono>
#include <deque>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "app/cli_options.h"
#include "app/exercise/live_check.h"
#include "app/window/cache_warmer.h"
#include "app/window/controls.h"
#include "app/window/panel.h"
#include "app/window/probe_view.h"
#include "app/window/shader_reload.h"
#include "app/window/shot_writer.h"
#include "app/window/single_view.h"
#include "app/window/surface.h"
#include "app/window/window_view.h"
#include "overlay/overlay.h"
#include "present/presenter.h"
#include "render/live_renderer.h"

namespace halfway::app {

// "FRAME:WxH[,FRAME:WxH...]" for --resize-at.
struct ScriptedResize {
    int frame = -1, width = 0, height = 0;
};
std::vector<ScriptedResize> parseResize(const std::string& text);

// Where a screenshot goes: FILE.png, plus FILE.exr when asked for or when FILE ends in .exr
// (then the PNG is FILE with .png); the extension in any case.
struct ShotFiles {
    std::filesystem::path png, exr;
};
ShotFiles shotFiles(const std::filesystem::path& file, bool exr);

// The window's command line, checked.
struct LoopOptions {
    int frames = 0; // 0: until closed
    std::vector<ScriptedKey> script;
    std::vector<ScriptedResize> resizes;
    std::string screenshot, screenshotUi; // of the last frame of `frames`; empty: none
    bool screenshotExr = false;
    bool ui = true;    // the panel at start-up
    std::string probe; // --probe X,Y: the pixel the probe pins from the start
    double orbit = 0;  // degrees per frame about the target
    PresentPath present = PresentPath::Auto;
    bool vsync = true;
    present::TestFaults faults; // --test-faults (docs/testing.md)
    // --test-panel-text: the last frame's panel as ImGui logs its text (docs/testing.md).
    std::filesystem::path panelText;
    // --exercise: the learner's shader is checked after every save (the panel shows the verdict).
    const exercise::Exercise* exercise = nullptr;
    // --cache-warmer: on a CPU device, draw what a key press away needs, and what a key asked
    // for, once on devices of their own first (app/window/cache_warmer.h).
    bool cacheWarmer = true;
};

// What the GLFW callbacks collect between two polls. Installed on construction, before the
// panel's, which chain to them.
struct WindowInput {
    explicit WindowInput(GLFWwindow* window);
    WindowInput(const WindowInput&) = delete;
    WindowInput& operator=(const WindowInput&) = delete;
    std::vector<int> pressed;
    double scroll = 0;
};

class WindowLoop {
  public:
    // `left`: the window's settings (with a split, its left side's); `right`: --split's right
    // side. Opens the window, the device, the presenter and the renderer.
    WindowLoop(const LoopOptions& options, const RenderOptions& render, Prepared left,
               std::optional<Prepared> right);
    WindowLoop(const WindowLoop&) = delete;
    WindowLoop& operator=(const WindowLoop&) = delete;

    // Until the window closes, a key quits, or `frames` frames are presented.
    void run();
    // {"frames":N,"frame_ms":{...}} over frames 2..N (and the pinned probe), for --frames.
    std::string exitLine();
    const vk::Context& context() const { return context_; }
    // The validation layer's messages on the exercise check's device (--exercise), which has its
    // own.
    int checkValidationMessages() const { return check_ ? check_->validationMessages() : 0; }
    int warmerValidationMessages() const { return warmer_ ? warmer_->validationMessages() : 0; }

  private:
    using Clock = std::chrono::steady_clock;
    // The input the panel left to the window, once its keys have been applied.
    struct FrameInput {
        double dt = 0; // the time since the previous frame began: the previous frame's length
        Reaction reaction;
        double x = 0, y = 0;      // the cursor, in window coordinates
        bool pointerFree = false; // the pointer is not the panel's
    };
    // What the frame must do beyond drawing: its screenshots.
    struct FramePlan {
        double dt = 0;
        bool lastFrame = false;
        bool shot = false;   // the presenter copies this frame out
        bool uiShot = false; // --screenshot-ui's
        ShotFiles files;     // --screenshot's, or P's
        bool linear = false; // the renderer keeps the radiance (the screenshot's EXR)
        // The frame is the first drawn with a shader saved again: said once it is presented.
        std::optional<ShaderReload> reloaded;
    };

    // Polls; the keys and the pointer the panel does not want go to the loop, the view and the
    // camera. Nothing when the window is to close.
    std::optional<FrameInput> input();
    // The probe, the panel's widgets, the presenter's images, the view's preparation for the
    // settings (and the other view's, built ahead). Nothing while the window is minimized.
    std::optional<FramePlan> update(const FrameInput& in);
    // Takes the presenter's next image and has the view draw into it. Nothing when the images
    // are out of date.
    std::optional<present::Frame> record(const FramePlan& plan);
    // The panel over the frame.
    void overlay(const FramePlan& plan, const present::Frame& f);
    // Presents, hands the screenshots to their thread, and times the frame.
    void deliver(const FramePlan& plan, const present::Frame& f);
    // After a frame `ms` long: whether the next ones are paced. On a CPU device a learner's
    // save is compiled, its code drawn on the cache warmer's lane (WindowView::buildingShading)
    // and, with --exercise, checked on the check's device, all on the cores the frames use.
    // Unpaced, the frames take both cores and those threads preempt a frame's rasterizer
    // threads at random: a save's slowest frame 2-4x the median. Paced, each frame begins
    // kPaceFactor times the median of the unpaced frames before after the one before: the
    // cores are the save's for the rest, and the frames stay even until it is drawn and
    // checked. A key's new settings are not paced for: keys come often (a run with a key every
    // 10 frames paced most of its frames, its median doubled), and their waits are short.
    void pace(double ms);
    static constexpr double kPaceFactor = 2.0;

    // This frame's keys, typed and scripted, into `r`; false when one quits.
    bool keys(bool rightHeld, Reaction& r);
    // V: the other view is shown from the next frame on.
    void swapViews();
    void verbose(const std::string& line) const; // --verbose's "halfway: window: LINE"
    // A learner's shader saved again: a compile the reloader finished is drawn once its
    // pipelines are compiled (the single view switches), its errors shown meanwhile; the
    // exercise check's verdicts taken.
    void takeReload();
    void reloadDrawn(const ShaderReload& reload);
    // A frame of the learner's shader ran past --timeout (vk::Context::frameOverdue, on the
    // waiting thread): the title says so while the device ends it. The next update() goes back
    // to the last good shader, or halfway's own, and the panel says why.
    void frameOverdue();
    void leaveOverdueShader();
    bool givenUp(const std::shared_ptr<const render::ForwardShading>& shading) const;

    LoopOptions options_;
    bool verbose_;
    // Members in creation order; destruction runs bottom-up.
    // Every learner's shading drawn so far: the scene resources key their pipelines by a
    // shading's address, so none may be freed before them.
    std::vector<std::shared_ptr<const render::ForwardShading>> shadings_;
    GlfwSession glfw_;
    Window window_;
    vk::Context context_;
    Controls controls_;
    WindowInput input_;
    Panel panel_;
    ProbeView probe_;
    std::unique_ptr<present::Presenter> presenter_;
    int frame_ = 0;
    // The single view builds the scene resources once for the scene file: settings changes and
    // the other view reuse its textures and pipelines.
    std::unique_ptr<CacheWarmer> warmer_; // before the view that hands it settings
    std::unique_ptr<SingleView> single_;
    // The view V swaps with the single one (the split view), built from the start and kept.
    std::unique_ptr<WindowView> other_;
    WindowView* view_ = nullptr; // the one shown
    int revision_ = 0;     // ViewFrame::revision: frames whose keys or widgets changed settings
    int settledSince_ = 0; // the first frame of the single view's settings as they are
    overlay::Overlay overlay_;
    // After the views, whose frames are in flight, so destroyed before them: however the loop
    // ends (a throw from acquire, present or a PNG write included), the device is idle first.
    present::IdleGuard idle_;
    ShotWriter shots_; // destroyed first: it writes what was queued, which holds no Vulkan object
    std::unique_ptr<ShaderReloader> reloader_;   // with --fragment or --vertex
    std::unique_ptr<exercise::LiveCheck> check_; // with --exercise
    std::vector<scene::Scene> caseScenes_;       // its cases' scenes, as the grader sets them
    // The case whose camera, lights and exponent the window shows now; -1: none.
    int caseOnScreen() const;
    std::optional<ShaderReload> reloading_; // compiled, its pipelines not yet drawn
    // The check of a save, handed to check_ once its shading is drawn (or its pipeline failed):
    // the check's device work does not share the cores with the compile and the code build
    // the save's first frame waits for.
    struct CheckAfterDraw {
        std::shared_ptr<const render::ForwardShading> shading;
        int serial = 0;
    };
    std::optional<CheckAfterDraw> checkAfterDraw_;
    void submitCheck();
    Clock::time_point reloadTaken_;            // when reloading_ was taken
    double timeout_ = 0;                       // --timeout
    std::optional<Clock::time_point> overdue_; // when a frame ran past it
    // Shadings given up on for a frame past --timeout: never gone back to.
    std::vector<std::shared_ptr<const render::ForwardShading>> overdueShadings_;
    // --verbose: the save whose frames are timed and the frame that first drew it (-1: not
    // yet), and the slowest of them so far.
    std::optional<std::pair<int, int>> reloadFrames_;
    double reloadSlowest_ = 0;
    ShaderReport shaderReport_;

    std::deque<double> frameMs_; // the last 60, for the title's median
    std::deque<double> freeMs_;  // the last 60 frames not paced, whose median pace() scales
    double paceMs_ = 0;          // the shortest frame while paced; 0: not paced
    int pacedFrames_ = 0;        // since paceMs_ was set, for --verbose
    Clock::time_point last_ = Clock::now();
    double lastX_ = 0, lastY_ = 0;
    bool looking_ = false;
    int shotCount_ = 0, scriptedUpTo_ = -1;
    bool pendingShot_ = false;                  // P or F12 pressed, not yet saved
    std::vector<double> timedFrames_;           // frame times of frames 2..N, for the exit line
    std::optional<render::PassTimes> gpuTimes_; // the recorded slot's last frame's, for the panel
    vk::ImageState overlayFrom_ = vk::ImageState::ColorAttachment; // where record() left the frame
    std::optional<int> lastSlot_;                                  // the slot it recorded
};

} // namespace halfway::app
