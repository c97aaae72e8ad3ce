// The cache warmer's lanes: each a thread with its own device and live renderer, one small frame
// per settings.
#include "app/window/cache_warmer.h"

#include <sys/resource.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <exception>
#include <map>
#include <optional>
#include <utility>

#include "vk/commands.h"
#include "vk/resources.h"

namespace halfway::app {

namespace {
std::atomic<int> leftRunning{0};
} // namespace

int CacheWarmer::left() {
    return leftRunning.load();
}

bool CacheWarmer::Drawn::all(const std::vector<render::PipelineKey>& keys) {
    std::lock_guard lock(mutex);
    return std::ranges::all_of(keys, [&](const auto& key) { return pipelines.contains(key); });
}

void CacheWarmer::Drawn::add(const render::ShadingChoice& shading,
                             const std::vector<render::PipelineKey>& keys) {
    std::lock_guard lock(mutex);
    if (shading.file && std::ranges::find(shadings, shading.file) == shadings.end())
        shadings.push_back(shading.file);
    pipelines.insert(keys.begin(), keys.end());
}

CacheWarmer::CacheWarmer(std::function<vk::Context()> open, scene::Scene sceneFile,
                         render::ShadingChoice shading, int aheadNiceness, int wantedNiceness)
    : open_(std::move(open)), sceneFile_(std::move(sceneFile)), shading_(std::move(shading)) {
    start(ahead_, aheadNiceness, /*wanted=*/false);
    start(wanted_, wantedNiceness, /*wanted=*/true);
}

void CacheWarmer::start(Lane& lane, int niceness, bool wanted) {
    lane.state->open = !wanted;
    // Each thread keeps its own copies: a lane left running outlives the warmer.
    lane.thread = std::thread(
        [state = lane.state, drawn = drawn_, open = open_, scene = sceneFile_, shading = shading_,
         niceness, wanted] { run(state, drawn, open, scene, shading, niceness, wanted); });
}

CacheWarmer::~CacheWarmer() {
    stop(ahead_);
    stop(wanted_);
}

void CacheWarmer::stop(Lane& lane) {
    State& s = *lane.state;
    std::unique_lock lock(s.mutex);
    s.stop = true;
    s.queue.clear();
    s.wake.notify_all();
    if (s.idle.wait_for(lock, std::chrono::milliseconds(kStopWaitMs), [&] { return s.finished; })) {
        lock.unlock();
        lane.thread.join();
        return;
    }
    ++leftRunning; // the thread owns what it uses: State is shared, the rest its own
    s.left = true;
    lock.unlock();
    lane.thread.detach();
}

void CacheWarmer::warm(const render::ShadingChoice& shading,
                       std::vector<render::LiveRenderer::Settings> settings) {
    if (settings.empty()) return;
    {
        // The window has drawn its first frame: the wanted lane opens its device, and draws the
        // last of these (a screenshot's, near the window's own) once, so that its textures and
        // the code all settings share are there before the first key waits for it.
        State& s = *wanted_.state;
        std::lock_guard lock(s.mutex);
        if (!s.open) {
            s.queue.assign(1, Job{shading, std::move(settings.back())});
            settings.pop_back(); // not the ahead lane's too
        }
        s.open = true;
        s.wake.notify_all();
    }
    State& s = *ahead_.state;
    std::lock_guard lock(s.mutex);
    s.queue.clear();
    for (auto& one : settings)
        s.queue.push_back({shading, std::move(one)});
    s.wake.notify_all();
}

bool CacheWarmer::drawnOrAsk(const render::ShadingChoice& shading,
                             const render::LiveRenderer::Settings& settings,
                             const std::vector<render::PipelineKey>& pipelines) {
    if (drawn_->all(pipelines)) return true;
    {
        std::lock_guard lock(drawn_->mutex);
        const auto warm = drawn_->cacheWarm.find(codeOf(shading));
        if (warm != drawn_->cacheWarm.end() && warm->second) return true;
    }
    State& s = *wanted_.state;
    std::lock_guard lock(s.mutex);
    if (!s.failure.empty()) return true; // it cannot draw them: nothing waits for it
    if (asked_ == pipelines) return false;
    asked_ = pipelines;
    s.queue.assign(1, Job{shading, settings});
    s.open = true;
    s.wake.notify_all();
    return false;
}

void CacheWarmer::waitIdle() {
    for (State* s : {ahead_.state.get(), wanted_.state.get()}) {
        std::unique_lock lock(s->mutex);
        s->idle.wait(lock, [&] {
            return ((!s->open || s->opened) && s->queue.empty() && !s->busy) || s->stop;
        });
    }
}

int CacheWarmer::drawn() const {
    int n = 0;
    for (State* s : {ahead_.state.get(), wanted_.state.get()}) {
        std::lock_guard lock(s->mutex);
        n += s->drawn;
    }
    return n;
}

int CacheWarmer::validationMessages() const {
    int n = 0;
    for (State* s : {ahead_.state.get(), wanted_.state.get()}) {
        std::lock_guard lock(s->mutex);
        n += s->validationMessages;
    }
    return n;
}

std::string CacheWarmer::failure() const {
    for (State* s : {ahead_.state.get(), wanted_.state.get()}) {
        std::lock_guard lock(s->mutex);
        if (!s->failure.empty()) return s->failure;
    }
    return {};
}

void CacheWarmer::run(const std::shared_ptr<State>& state, const std::shared_ptr<Drawn>& drawn,
                      const std::function<vk::Context()>& open, const scene::Scene& sceneFile,
                      const render::ShadingChoice& shading, int niceness, bool probe) {
    State& s = *state;
    {
        std::unique_lock lock(s.mutex);
        s.wake.wait(lock, [&] { return s.open || s.stop; });
    }
    // Before the device: the driver's threads it starts inherit this thread's priority.
    if (niceness > 0) setpriority(PRIO_PROCESS, id_t(gettid()), niceness);
    // Everything of the device lives on this thread, and is destroyed here, device last.
    std::optional<vk::Context> context;
    // The first shading's renderer, and the last other one's over the same scene resources (a
    // learner's shader saved again: the text before is not drawn again).
    std::optional<render::LiveRenderer> first;
    std::unique_ptr<render::LiveRenderer> other;
    std::map<::vk::Format, vk::Image> images; // what it draws into, one per format
    std::string failed;
    try {
        if (!s.stop) {
            context.emplace(open());
            first.emplace(*context, sceneFile, shading, 1);
        }
    } catch (const std::exception& e) {
        failed = std::string("the cache warmer's device: ") + e.what();
    }
    std::unique_lock lock(s.mutex);
    s.failure = failed;
    s.opened = true;
    for (;;) {
        s.idle.notify_all();
        s.wake.wait(lock, [&] { return !s.queue.empty() || s.stop; });
        if (s.stop) break;
        Job job = std::move(s.queue.front());
        s.queue.pop_front();
        render::LiveRenderer::Settings& settings = job.settings;
        if (!s.failure.empty()) continue; // it warms nothing, and the window goes on as without it
        s.busy = true;
        lock.unlock();
        try {
            if (job.shading != first->shadingChoice() &&
                (!other || other->shadingChoice() != job.shading))
                other = std::make_unique<render::LiveRenderer>(*context, first->sharedResources(),
                                                               job.shading, 1);
            render::LiveRenderer& renderer =
                job.shading == first->shadingChoice() ? *first : *other;
            const std::vector<render::PipelineKey> pipelines = renderer.pipelinesOf(settings);
            if (!drawn->all(pipelines)) {
                // Small, and the same formats and state as the window's: llvmpipe's code for a
                // pipeline depends on those, not on the size.
                const ::vk::Extent2D window = settings.live.extent;
                const auto width = std::uint32_t(std::max(
                    1.0, std::round(double(kHeight) * window.width / std::max(1u, window.height))));
                settings.live.extent = ::vk::Extent2D{width, kHeight};
                settings.live.eitherEncoding = false; // drawn once compiled: no sibling view
                const ::vk::Format format = settings.live.targetFormat;
                auto image = images.find(format);
                if (image == images.end() || image->second.desc.extent != settings.live.extent) {
                    using Usage = ::vk::ImageUsageFlagBits;
                    images.erase(format);
                    image = images
                                .emplace(format, vk::createImage(*context,
                                                                 {.format = format,
                                                                  .extent = settings.live.extent,
                                                                  .usage = Usage::eColorAttachment |
                                                                           Usage::eTransferDst |
                                                                           Usage::eTransferSrc}))
                                .first;
                }
                renderer.configure(settings);
                const render::ColorTarget target{.image = *image->second.image,
                                                 .view = *image->second.view,
                                                 .before = vk::ImageState::Undefined};
                // llvmpipe builds or reads the code in the draw, not in configure().
                const auto start = std::chrono::steady_clock::now();
                vk::submitAndWait(*context, [&](const ::vk::raii::CommandBuffer& cmd) {
                    renderer.record(cmd, settings.scene, 0, target, vk::ImageState::TransferSrc);
                });
                const bool found = std::chrono::steady_clock::now() - start < kFoundInCache;
                drawn->add(job.shading, pipelines);
                if (probe) {
                    std::lock_guard drawnLock(drawn->mutex);
                    drawn->cacheWarm.try_emplace(codeOf(job.shading), found);
                }
                lock.lock();
                ++s.drawn;
            } else {
                lock.lock();
            }
        } catch (const std::exception& e) {
            lock.lock();
            s.failure = std::string("the cache warmer: ") + e.what();
        }
        s.busy = false;
        s.validationMessages = context->validationMessages();
    }
    lock.unlock();
    other.reset();
    first.reset();
    images.clear();
    context.reset();
    lock.lock();
    s.finished = true;
    if (s.left) --leftRunning;
    s.idle.notify_all();
}

} // namespace halfway::app
