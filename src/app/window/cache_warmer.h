// Fills Mesa's shader cache ahead of a key press, on a CPU device. llvmpipe builds a pipeline's
// machine code at its first draw, not when the pipeline is created, and keeps it in the disk
// cache: a pipeline the window compiled ahead still costs the frame that first draws it tens
// of milliseconds, until some run has drawn it once. So the warmer draws settings once, small,
// on devices of its own whose queues run beside the window's, and the window's first draw then
// finds that code in the cache.
//
// It has two lanes, each a thread with its own device: one draws what a key press away needs,
// at the lowest priority, so that the window's frames come first; the other draws the settings
// a key has just asked for and the window is waiting for (LiveRenderer::setCodeReady), at the
// window's priority, so that the wait stays short. A thread's priority is fixed when its
// device's threads are started (they inherit it), and an unprivileged process cannot raise it
// again: hence two devices, not one.
//
// Each settings come with the shading they are drawn with: the window's first, another built-in
// one, or a learner's shader saved again, whose every new text meets an empty cache. A lane
// draws them with a renderer of that shading over its one set of scene resources. A learner's
// shader that loops for ever costs the lane, not the window: llvmpipe stops any shader's loops
// after 65535 turns, and the window waits at most LiveRenderer::kCodeWaitSeconds.
#pragma once

#include <chrono>
#include <condition_variable>
#include <deque>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include "render/forward_shading.h"
#include "render/live_renderer.h"
#include "render/scene_resources.h"
#include "scene/scene.h"
#include "vk/context.h"

namespace halfway::app {

class CacheWarmer {
  public:
    // The height of what is drawn; the width keeps the window's aspect, so that the same
    // objects are seen.
    static constexpr std::uint32_t kHeight = 18;

    // `open` opens a device (the window's, --device), on a lane's thread; `sceneFile` and
    // `shading`: the window's first renderer's. `aheadNiceness`: the ahead lane's thread's and its
    // device's threads' priority, from 0 to 19 (the window's frames come first);
    // `wantedNiceness`: the wanted lane's. The ahead lane opens its device at once, the wanted
    // lane at the first warm() (and draws its last settings) or drawnOrAsk(): after the
    // window's first frame.
    CacheWarmer(std::function<vk::Context()> open, scene::Scene sceneFile,
                render::ShadingChoice shading, int aheadNiceness, int wantedNiceness);
    ~CacheWarmer();
    CacheWarmer(const CacheWarmer&) = delete;
    CacheWarmer& operator=(const CacheWarmer&) = delete;

    // The ahead lane draws these settings of `shading` once each, in order, in place of any not
    // drawn yet: those were a key press away from settings the window has left. Settings whose
    // pipelines either lane has drawn already are passed over.
    void warm(const render::ShadingChoice& shading,
              std::vector<render::LiveRenderer::Settings> settings);
    // Whether either lane has drawn every one of `pipelines`, or their code is likely in Mesa's
    // cache already: the wanted lane's first draw of the code they come from (halfway's
    // shaders, or one text of a learner's) found its code there, so runs before filled the
    // cache, and waiting would only delay the key. For halfway's shaders that first draw is
    // the window's screenshot settings, which the window has not drawn and every run's wanted
    // lane draws first. Also true when the warmer cannot draw: nothing should wait for it. If
    // not, the wanted lane draws `settings` of `shading` (whose pipelines they are) next, in
    // place of what it was asked before and has not started.
    bool drawnOrAsk(const render::ShadingChoice& shading,
                    const render::LiveRenderer::Settings& settings,
                    const std::vector<render::PipelineKey>& pipelines);
    // Blocks until neither lane is opening its device or has anything waiting or being drawn
    // (tests).
    void waitIdle();
    // Settings drawn so far by both lanes, and the validation layer's messages on their devices.
    int drawn() const;
    int validationMessages() const;
    // Why it draws nothing (a device could not be opened, or a draw failed); empty while it
    // works. Said once on stderr with --verbose.
    std::string failure() const;

    // Lanes whose thread was still drawing when the warmer was destroyed: the process ends
    // without waiting for it (main: std::_Exit once the command is done), as a thread at nice 19
    // on a busy machine may take seconds to finish a pipeline's compile. What it leaves undone
    // is a cache entry not written, and Mesa writes each entry whole or not at all.
    static int left();

  private:
    // Settings and the shading they are drawn with.
    struct Job {
        render::ShadingChoice shading;
        render::LiveRenderer::Settings settings;
    };
    // Where code comes from, as the cache sees it: halfway's shaders (null), which every run
    // shares, or one text of a learner's shader.
    static const render::ForwardShading* codeOf(const render::ShadingChoice& shading) {
        return shading.file.get();
    }
    // The pipelines either lane has drawn, shared by both threads, and whether the wanted
    // lane's first draw of each code's found it in the cache (none until it is done). A key's
    // shading is kept alive here, so that no other shading takes its address.
    struct Drawn {
        std::mutex mutex;
        std::set<render::PipelineKey> pipelines;
        std::map<const render::ForwardShading*, bool> cacheWarm;
        std::vector<std::shared_ptr<const render::ForwardShading>> shadings;
        bool all(const std::vector<render::PipelineKey>& keys);
        void add(const render::ShadingChoice& shading,
                 const std::vector<render::PipelineKey>& keys);
    };
    // A wanted lane's draw that took less found its code in Mesa's cache: here such draws took
    // 9-20 ms, and those that built it 98-140 ms.
    static constexpr std::chrono::milliseconds kFoundInCache{40};
    // What a lane's thread shares with the warmer, and keeps alive past it when it is left.
    struct State {
        std::mutex mutex;
        std::condition_variable wake, idle;
        std::deque<Job> queue;
        bool open = false;   // open the device now, with or without settings to draw
        bool opened = false; // its device opened, or failed to
        bool busy = false, stop = false, finished = false, left = false;
        int drawn = 0, validationMessages = 0;
        std::string failure;
    };
    struct Lane {
        std::shared_ptr<State> state = std::make_shared<State>();
        std::thread thread;
    };
    void start(Lane& lane, int niceness, bool wanted);
    // `probe`: its first draw of each code tells whether the cache holds it (the wanted lane).
    static void run(const std::shared_ptr<State>& state, const std::shared_ptr<Drawn>& drawn,
                    const std::function<vk::Context()>& open, const scene::Scene& sceneFile,
                    const render::ShadingChoice& shading, int niceness, bool probe);
    static void stop(Lane& lane);
    // How long the destructor waits for a draw in progress before it leaves the thread.
    static constexpr int kStopWaitMs = 100;

    std::function<vk::Context()> open_;
    scene::Scene sceneFile_;
    render::ShadingChoice shading_;
    std::shared_ptr<Drawn> drawn_ = std::make_shared<Drawn>();
    std::optional<std::vector<render::PipelineKey>> asked_; // the wanted lane's last settings'
    Lane ahead_, wanted_;
};

} // namespace halfway::app
