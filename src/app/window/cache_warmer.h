// Fills Mesa's shader cache ahead of a key press, on a CPU device. llvmpipe builds a pipeline's
// machine code at its first draw, not when the pipeline is created, and keeps it in the disk
// cache: a pipeline the window compiled ahead still costs the frame that first draws it tens
// of milliseconds, until some run has drawn it once. So the warmer draws what a key press away
// needs once, small, on a device of its own whose queue runs beside the window's, and the
// window's first draw then finds that code in the cache.
#pragma once

#include <condition_variable>
#include <deque>
#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "render/forward_shading.h"
#include "render/live_renderer.h"
#include "scene/scene.h"
#include "vk/context.h"

namespace halfway::app {

class CacheWarmer {
  public:
    // The height of what is drawn; the width keeps the window's aspect, so that the same
    // objects are seen.
    static constexpr std::uint32_t kHeight = 18;

    // `open` opens its device (the window's, --device), on its thread; `sceneFile` and
    // `shading`: the window's renderer's. `niceness`: its thread's and its device's threads'
    // (they inherit it), from 0 to 19: the window's frames come first.
    CacheWarmer(std::function<vk::Context()> open, scene::Scene sceneFile,
                render::ShadingChoice shading, int niceness);
    ~CacheWarmer();
    CacheWarmer(const CacheWarmer&) = delete;
    CacheWarmer& operator=(const CacheWarmer&) = delete;

    // The shading whose pipelines it draws.
    const render::ShadingChoice& shading() const { return shading_; }
    // Draws these settings once each, in order, in place of any not drawn yet: those were a
    // key press away from settings the window has left.
    void warm(std::vector<render::LiveRenderer::Settings> settings);
    // Blocks until nothing is waiting or being drawn (tests).
    void waitIdle();
    // Settings drawn so far, and the validation layer's messages on its device.
    int drawn() const;
    int validationMessages() const;
    // Why it draws nothing (its device could not be opened, or a draw failed); empty while it
    // works. Said once on stderr with --verbose.
    std::string failure() const;

    // Warmers whose thread was still drawing when they were destroyed: the process ends
    // without waiting for it (main: std::_Exit once the command is done), as a thread at nice 19
    // on a busy machine may take seconds to finish a pipeline's compile. What it leaves undone
    // is a cache entry not written, and Mesa writes each entry whole or not at all.
    static int left();

  private:
    // What the thread shares with the warmer, and keeps alive past it when it is left.
    struct State {
        std::mutex mutex;
        std::condition_variable wake, idle;
        std::deque<render::LiveRenderer::Settings> queue;
        bool busy = false, stop = false, finished = false, left = false;
        int drawn = 0, validationMessages = 0;
        std::string failure;
    };
    static void run(const std::shared_ptr<State>& state, const std::function<vk::Context()>& open,
                    const scene::Scene& sceneFile, const render::ShadingChoice& shading,
                    int niceness);
    // How long the destructor waits for a draw in progress before it leaves the thread.
    static constexpr int kStopWaitMs = 100;

    render::ShadingChoice shading_;
    std::shared_ptr<State> state_;
    std::thread thread_;
};

} // namespace halfway::app
