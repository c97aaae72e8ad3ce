// The cache warmer's thread: its own device and live renderer, one small frame per settings.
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

CacheWarmer::CacheWarmer(std::function<vk::Context()> open, scene::Scene sceneFile,
                         render::ShadingChoice shading, int niceness)
    : shading_(shading), state_(std::make_shared<State>()) {
    thread_ = std::thread([state = state_, open = std::move(open), scene = std::move(sceneFile),
                           shading = std::move(shading),
                           niceness] { run(state, open, scene, shading, niceness); });
}

CacheWarmer::~CacheWarmer() {
    std::unique_lock lock(state_->mutex);
    state_->stop = true;
    state_->queue.clear();
    state_->wake.notify_all();
    if (state_->idle.wait_for(lock, std::chrono::milliseconds(kStopWaitMs),
                              [this] { return state_->finished; })) {
        lock.unlock();
        thread_.join();
        return;
    }
    ++leftRunning; // the thread owns what it uses: State is shared, the rest its own
    state_->left = true;
    lock.unlock();
    thread_.detach();
}

void CacheWarmer::warm(std::vector<render::LiveRenderer::Settings> settings) {
    {
        std::lock_guard lock(state_->mutex);
        state_->queue.assign(std::make_move_iterator(settings.begin()),
                             std::make_move_iterator(settings.end()));
    }
    state_->wake.notify_all();
}

void CacheWarmer::waitIdle() {
    std::unique_lock lock(state_->mutex);
    state_->idle.wait(lock,
                      [this] { return (state_->queue.empty() && !state_->busy) || state_->stop; });
}

int CacheWarmer::drawn() const {
    std::lock_guard lock(state_->mutex);
    return state_->drawn;
}

int CacheWarmer::validationMessages() const {
    std::lock_guard lock(state_->mutex);
    return state_->validationMessages;
}

std::string CacheWarmer::failure() const {
    std::lock_guard lock(state_->mutex);
    return state_->failure;
}

void CacheWarmer::run(const std::shared_ptr<State>& state, const std::function<vk::Context()>& open,
                      const scene::Scene& sceneFile, const render::ShadingChoice& shading,
                      int niceness) {
    // Before the device: the driver's threads it starts inherit this thread's priority.
    if (niceness > 0) setpriority(PRIO_PROCESS, id_t(gettid()), niceness);
    // Everything of the device lives on this thread, and is destroyed here, device last.
    std::optional<vk::Context> context;
    std::optional<render::LiveRenderer> renderer;
    std::map<::vk::Format, vk::Image> images; // what it draws into, one per format
    std::string failed;
    try {
        context.emplace(open());
        renderer.emplace(*context, sceneFile, shading, 1);
    } catch (const std::exception& e) {
        failed = std::string("the cache warmer's device: ") + e.what();
    }
    State& s = *state;
    std::unique_lock lock(s.mutex);
    s.failure = failed;
    for (;;) {
        s.idle.notify_all();
        s.wake.wait(lock, [&] { return !s.queue.empty() || s.stop; });
        if (s.stop) break;
        render::LiveRenderer::Settings settings = std::move(s.queue.front());
        s.queue.pop_front();
        if (!s.failure.empty()) continue; // it warms nothing, and the window goes on as without it
        s.busy = true;
        lock.unlock();
        try {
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
                            .emplace(format,
                                     vk::createImage(*context, {.format = format,
                                                                .extent = settings.live.extent,
                                                                .usage = Usage::eColorAttachment |
                                                                         Usage::eTransferDst |
                                                                         Usage::eTransferSrc}))
                            .first;
            }
            renderer->configure(settings);
            const render::ColorTarget target{.image = *image->second.image,
                                             .view = *image->second.view,
                                             .before = vk::ImageState::Undefined};
            vk::submitAndWait(*context, [&](const ::vk::raii::CommandBuffer& cmd) {
                renderer->record(cmd, settings.scene, 0, target, vk::ImageState::TransferSrc);
            });
            lock.lock();
            ++s.drawn;
        } catch (const std::exception& e) {
            lock.lock();
            s.failure = std::string("the cache warmer: ") + e.what();
        }
        s.busy = false;
        s.validationMessages = context->validationMessages();
    }
    lock.unlock();
    renderer.reset();
    images.clear();
    context.reset();
    lock.lock();
    s.finished = true;
    if (s.left) --leftRunning;
    s.idle.notify_all();
}

} // namespace halfway::app
