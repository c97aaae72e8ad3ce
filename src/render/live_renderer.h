// A scene drawn into a caller's images (a swapchain's) over its three lifetimes, frames in flight
// overlapping on the queue; new settings and cameras are taken in place, and new settings are
// drawn once their pipelines are compiled.
#pragma once

#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "base/error.h"
#include "image/image.h"
#include "render/forward_pass.h"
#include "render/forward_shading.h"
#include "render/frame_inputs.h"
#include "render/frame_recording.h"
#include "render/frame_targets.h"
#include "render/scene_resources.h"
#include "scene/scene.h"
#include "vk/commands.h"
#include "vk/context.h"
#include "vk/resources.h"

namespace halfway::render {

// The GPU milliseconds of one live frame's passes, from its timestamps.
struct PassTimes {
    double scene = 0;            // the forward pass
    std::optional<double> gamma; // compute's gamma pass (--gamma compute only)
    double total = 0;            // the whole frame, the copy into the caller's image included
};

// How a LiveRenderer shows the scene: everything but the scene itself.
struct LiveSettings {
    ::vk::Extent2D extent{};
    ::vk::Format targetFormat = ::vk::Format::eUndefined; // the caller's images' (swapchain)
    // The caller's images come with a view in the other encoding too (ColorTarget::siblingView):
    // settings that switch between sRGB and UNORM then keep drawing the ones before until
    // their pipelines are compiled, into the sibling view.
    bool eitherEncoding = false;
    scene::ResolvedOutput output;
    bool readLinear = false; // keep the linear radiance for linear() (a screenshot's EXR)
};

// A scene drawn into a caller's images, frames in flight overlapping on the queue. The scene
// resources are built once; new settings reuse them (a new variant compiles once and is kept);
// the targets are rebuilt only when the extent or formats change.
//
// New settings need not stall the frame: configure(..., wait = false) switches at once only when
// their pipelines are compiled; until then the frames keep drawing the settings before, the
// scene resources' worker compiles what is missing, and record() switches when it is done.
// prefetch() queues, after each switch, what the settings one key press away need, so that a
// key usually finds them ready; those compiles come after any the frames wait for, and the
// ones not started are forgotten at the next configure(). A shininess that keeps changing ([ and ]
// held, a slider) is drawn with the runtime-exponent variant (ForwardOptions::runtimeExponent: the
// same shading, pow of the material's shininess), and the variant with the exponent baked in is
// compiled once the shininess has stayed the same for kSettleSeconds. The switch is a choice over
// waiting for the compile on the render thread: the frame never waits for a compile it can do
// without. New settings whose compile fails in the worker are never drawn: nothing waits for
// them any more, the frames keep the settings before, and failure() says why.
//
// On a CPU device a compiled pipeline is not yet machine code: llvmpipe builds that at the
// pipeline's first draw, tens of milliseconds in the frame that draws it, unless Mesa's shader
// cache has it. With setCodeReady(), settings whose pipelines this renderer has not drawn are
// switched to once the callback says their code is built (the window's CacheWarmer draws them
// on a device of its own, which leaves the code in the cache), or kCodeWaitSeconds after
// their pipelines were compiled, whichever comes first; the frames keep the settings before
// meanwhile, as they do while a compile runs.
class LiveRenderer {
  public:
    // How long a shininess stays the same before its baked-in exponent is compiled.
    static constexpr double kSettleSeconds = 0.5;
    // How long compiled settings wait for setCodeReady()'s callback before they are drawn anyway.
    static constexpr double kCodeWaitSeconds = 0.5;

    // `sceneFile`: the scene as loaded, whose objects every later scene() keeps (the controls
    // change materials, lights, the camera and the output, never the objects' textures).
    // `log` hears what the scene resources build (--verbose) and when new settings are drawn.
    LiveRenderer(const vk::Context& context, const scene::Scene& sceneFile, ShadingChoice shader,
                 int framesInFlight, ModuleSource modules = {},
                 std::function<void(const std::string&)> log = {});
    // Over another live renderer's scene resources (a split view's halves): its textures and
    // pipelines are shared, and what either builds is kept for both.
    LiveRenderer(const vk::Context& context, std::shared_ptr<SceneResources> resources,
                 ShadingChoice shader, int framesInFlight);
    ~LiveRenderer();

    // The materials, lights and output of the frames recorded from now on. With `wait` false
    // and targets that still fit the caller's images (same extent and format), settings whose
    // pipelines are not compiled yet are drawn once they are (see the class comment); else the
    // missing pipelines are compiled here. Textures and maps of a new decode are uploaded here.
    // Waits for the device only when the targets must be rebuilt; returns whether they were.
    bool configure(const scene::Scene& scene, const LiveSettings& settings, bool wait = true);
    // Queues for the worker the pipelines `scene` under `output` would need in this
    // renderer's images (a format of the same kind, sRGB or UNORM, as the output asks), and
    // uploads the textures and maps of its decodes; a shininess alone changed queues the current
    // settings' runtime-exponent variant instead of a variant per value.
    void prefetch(const scene::Scene& scene, const scene::ResolvedOutput& output);
    // Builds now, on this thread, the targets `scene` under `output` draws into when they are
    // not the current ones (compute's intermediate, code buffer and gamma pass), and runs that
    // pass once: llvmpipe builds a compute shader's code at its first dispatch, ~15 ms at
    // 1280x720 that would otherwise fall in the first frame of the new mode. They are kept
    // beside the current targets until the settings switch to them.
    void prepare(const scene::Scene& scene, const scene::ResolvedOutput& output);
    // Queues for the worker, as prefetch() does, the pipelines a screenshot of the settings last
    // configured draws with (they also write the radiance), in the order asked among what a
    // key press away needs; returns whether they are compiled.
    bool prefetchShot();
    // The same, and builds now, on this thread, the targets it draws into: those that also keep
    // the radiance (its attachment and readback, their pages written once per size), kept
    // beside the current ones. A screenshot's frame then swaps targets and compiles nothing.
    // Returns whether all of it is ready; a caller asks again until it is (another renderer's
    // configure() over the same resources forgets what was queued ahead).
    bool prepareShot();
    // Uploads the textures `output`'s decode mode reads and the maps of its map decode, as
    // prefetch() would: an upload is device work on the one queue, so a caller that queues
    // compiles later uploads now.
    void prefetchTextures(const scene::ResolvedOutput& output) {
        resources_->upload(output.textureDecode, mapReading(output));
    }
    // Queues for the worker what `scene` under `settings` draws with, as frames waiting for it
    // would, and returns whether all of it is compiled; failureFor() says when a compile of it
    // failed. For a renderer not drawing yet (a new shading's): once this is true, configure()
    // compiles nothing on the calling thread.
    bool request(const scene::Scene& scene, const LiveSettings& settings) {
        return readyFor({.scene = scene, .live = settings});
    }
    std::optional<Error> failureFor(const scene::Scene& scene, const LiveSettings& settings) {
        return failureOf({.scene = scene, .live = settings});
    }
    // For a renderer not drawing yet, whose first frame would build the code otherwise: whether
    // the machine code of what `scene` under `settings` draws with is built (setCodeReady's
    // callback, asked here, has it built when it is not), or kCodeWaitSeconds have passed since
    // this found its pipelines compiled. Asked once a frame.
    bool codeReadyFor(const scene::Scene& scene, const LiveSettings& settings);
    // How long since codeReadyFor() found the pipelines it was last asked for compiled: the
    // wait for their code so far (0 before).
    double codeWaitMs() const;
    // Takes `from`'s targets and spares before this renderer's first configure(): `from` is
    // another shading's over the same scene resources, which this one replaces and which draws
    // nothing after. The first frame then draws into them where their spec is this one's, with
    // no new memory, whose pages fault at their first write.
    void takeTargets(LiveRenderer& from);
    const ShadingChoice& shadingChoice() const { return choice_; }
    // Whether nothing configured waits to be drawn: the frames draw exactly the last
    // configure()'s settings, or those failed to compile (failure()) and the frames keep the
    // settings before.
    bool current() const { return !wanted_ && (!drawn_.runtime || failure_); }
    // Why the last configure()'s settings are not drawn: the error of a compile they need that
    // failed in the scene resources' worker. None while they are drawn or still compiling.
    const std::optional<Error>& failure() const { return failure_; }
    // Draws the last configure()'s settings from the next record() on, compiling or waiting
    // for what they need (a screenshot, the last frame of a script); throws the error of a
    // compile they need that failed (failure()).
    void finish();
    // Rewrites slot `slot`'s inputs for `scene`'s camera (the caller makes sure the device is
    // done with the slot) and records the frame into `target`: it starts in its `before` state,
    // only its columns [x0, x1) are drawn, and it is left in `after`. First takes new settings
    // whose pipelines became ready.
    void record(const ::vk::raii::CommandBuffer& cmd, const scene::Scene& scene, int slot,
                const ColorTarget& target, vk::ImageState after);
    // The radiance of the last finished frame (readLinear only), as a handle the frames after
    // it do not write into: it may be read later, on another thread. The caller waits for the
    // frame.
    LinearReadback linear() const;
    // The pass times of the last frame recorded into slot `slot`, read once the caller knows
    // the device is done with it (the slot's fence signalled); never waits. None before the
    // slot's first frame, or where the queue writes none (timestampValidBits 0). The frame
    // copies its stamps into host memory: reading them calls nothing of the driver's.
    std::optional<PassTimes> gpuTimes(int slot) const;
    // Whether the frames recorded from now on write timestamps (on at first). Each stamp after
    // the first makes lavapipe finish the work before it: a window times its frames only while
    // it shows the times.
    void setTiming(bool on) { timing_ = on; }

    // Forgets what this renderer queued ahead and the worker has not started (another renderer
    // over the same resources keeps what it queued).
    void dropAhead() { resources_->dropAhead(this); }
    const SceneResources& resources() const { return *resources_; }
    const std::shared_ptr<SceneResources>& sharedResources() const { return resources_; }
    // How many sets of targets were built (current and spare), for tests.
    int targetSetsBuilt() const { return targetSetsBuilt_; }
    // Whether the memory of every spare set of targets has been written (touchSparesAhead), for
    // tests.
    bool sparesWritten() const;

    // Settings as configure() takes them; `runtime`: drawn with the runtime exponent.
    struct Settings {
        scene::Scene scene;
        LiveSettings live;
        bool runtime = false;
    };
    // What prefetch(scene, output) queues, and what prefetchShot() queues: settings that a live
    // renderer on another device draws with the same pipelines (the window's CacheWarmer).
    Settings aheadOf(const scene::Scene& scene, const scene::ResolvedOutput& output);
    Settings shotSettings() const { return shotOf(); }
    // Draws exactly `settings` (the runtime exponent where they say so) from the next record()
    // on, compiling here what they need, as configure(..., wait = true) does.
    bool configure(const Settings& settings);
    // The pipelines `settings` draw with, one per drawable object. Equal keys on two devices
    // are the same pipeline, with the same machine code.
    std::vector<PipelineKey> pipelinesOf(const Settings& settings);
    // Whether the machine code of `pipelines`, which `settings` draw with, is built where this
    // renderer's device finds it; when it is not, the callee has it built (see the class
    // comment). Called on the render thread, once a frame while settings wait.
    using CodeReady =
        std::function<bool(const Settings& settings, const std::vector<PipelineKey>& pipelines)>;
    void setCodeReady(CodeReady ready) { codeReady_ = std::move(ready); }

  private:
    // Settings configured but not drawn yet (or drawn with the runtime exponent).
    struct Wanted {
        Settings settings;
        std::chrono::steady_clock::time_point since; // when configure() asked for them
        int frames = 0;                              // frames recorded since
        bool exponentOnly = false; // only the shininess differs from the settings drawn before
        bool runtimeDrawn = false; // drawn with the runtime exponent, waiting to settle
        // When their pipelines were first found compiled: the wait for their code starts.
        std::optional<std::chrono::steady_clock::time_point> compiledAt;
    };
    // What every configure() does first: `wanted` checked, what was queued ahead forgotten,
    // its textures uploaded, nothing waiting to be drawn any more.
    void take(const Settings& wanted);
    Settings oneAway(const scene::Scene& scene, const scene::ResolvedOutput& output) const;
    Settings shotOf() const; // the last configured settings, keeping their radiance
    // Whether the code of what `settings` draw with is built: drawn by this renderer before,
    // or said so by codeReady_ (always, without one).
    bool codeBuilt(const Settings& settings);
    // The pipelines of `settings` this renderer has not drawn.
    std::vector<PipelineKey> notDrawnHere(const Settings& settings);
    // Whether code not built ahead has been waited for long enough: kCodeWaitSeconds since
    // `compiledAt`, which is set to now when it is not yet.
    static bool waitedForCode(std::optional<std::chrono::steady_clock::time_point>& compiledAt);
    // `settings` drawn with the runtime exponent.
    static Settings withRuntime(Settings settings);
    bool sameUnderRuntime(const Settings& a, const Settings& b);
    bool readyFor(const Settings& settings,
                  SceneResources::Urgency urgency = SceneResources::Urgency::Needed);
    bool compiledFor(const Settings& settings);
    std::optional<Error> failureOf(const Settings& settings);
    TargetSpec specOf(const Settings& settings) const;
    bool fitsTargets(const LiveSettings& settings) const;
    bool apply(const Settings& settings);
    bool buildSpare(const Settings& settings);
    void touchSparesAhead(const ::vk::raii::CommandBuffer& cmd);
    static constexpr std::uint32_t kBands = 8; // frames that write a new spare's pages, per part
    void advance();

    const vk::Context& context_;
    ShadingChoice choice_; // owns a learner's shading
    const ForwardShading& shading_;
    std::function<void(const std::string&)> log_;
    Settings drawn_;
    std::optional<Wanted> wanted_;
    std::optional<Error> failure_; // of the last configure()'s settings (failure())
    CodeReady codeReady_;
    std::set<PipelineKey> drawnHere_; // the pipelines of every settings applied
    // codeReadyFor()'s: the pipelines it was last asked for, and when they were found compiled.
    std::vector<PipelineKey> codeAsked_;
    std::optional<std::chrono::steady_clock::time_point> codeAskedCompiledAt_;
    // Members in creation order; destruction runs bottom-up.
    std::shared_ptr<SceneResources> resources_;
    FrameInputs inputs_;
    std::optional<ForwardPass> pass_;
    std::unique_ptr<FrameTargets> targets_;
    // Targets built ahead for settings one key press away that need others (a new gamma mode:
    // compute's intermediate and pass), and those left by a switch to them, oldest first.
    static constexpr std::size_t kSpares = 4;
    std::vector<std::unique_ptr<FrameTargets>> spares_;
    std::optional<Settings> spareFor_; // the next spare to build, once it can be
    int targetSetsBuilt_ = 0;
    // What each slot's last frame wrote of its range of kStampCount timestamps.
    struct Stamped {
        bool recorded = false;
        bool gamma = false;
    };
    std::vector<Stamped> stamped_;
    bool timing_ = true;
    StampClock stampClock_;                     // the queue's valid bits and period
    ::vk::raii::QueryPool timestamps_{nullptr}; // one range per slot; none without timestamps
    std::optional<vk::Buffer> stampCopies_;     // each slot's stamps, copied by its frame
};

} // namespace halfway::render
