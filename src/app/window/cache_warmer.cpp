// The cache warmer's thread: its own device and live renderer, one small frame per settings.
#include "app/window/cache_warmer.h"

#include <sys/resource.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <exception>
#include <map>
#include <optional>
#include <utility>

#include "vk/commands.h"
#include "vk/resources.h"

namespace halfway::app {

CacheWarmer::CacheWarmer(std::function<vk::Context()> open, scene::Scene sceneFile,
                         render::ShadingChoice shading, int niceness)
    : open_(std::move(open)), sceneFile_(std::move(sceneFile)), shading_(std::move(shading)),
      niceness_(niceness) {
    thread_ = std::thread([this] { run(); });
}

CacheWarmer::~CacheWarmer() {
    {
        std::lock_guard lock(mutex_);
        stop_ = true;
        queue_.clear();
    }
    wake_.notify_all();
    thread_.join();
}

void CacheWarmer::warm(std::vector<render::LiveRenderer::Settings> settings) {
    {
        std::lock_guard lock(mutex_);
        queue_.assign(std::make_move_iterator(settings.begin()),
                      std::make_move_iterator(settings.end()));
    }
    wake_.notify_all();
}

void CacheWarmer::waitIdle() {
    std::unique_lock lock(mutex_);
    idle_.wait(lock, [this] { return (queue_.empty() && !busy_) || stop_; });
}

int CacheWarmer::drawn() const {
    std::lock_guard lock(mutex_);
    return drawn_;
}

int CacheWarmer::validationMessages() const {
    std::lock_guard lock(mutex_);
    return validationMessages_;
}

std::string CacheWarmer::failure() const {
    std::lock_guard lock(mutex_);
    return failure_;
}

void CacheWarmer::run() {
    // Before the device: the driver's threads it starts inherit this thread's priority.
    if (niceness_ > 0) setpriority(PRIO_PROCESS, id_t(gettid()), niceness_);
    // Everything of the device lives on this thread, and is destroyed here, device last.
    std::optional<vk::Context> context;
    std::optional<render::LiveRenderer> renderer;
    std::map<::vk::Format, vk::Image> images; // what it draws into, one per format
    std::string failed;
    try {
        context.emplace(open_());
        renderer.emplace(*context, sceneFile_, shading_, 1);
    } catch (const std::exception& e) {
        failed = std::string("the cache warmer's device: ") + e.what();
    }
    std::unique_lock lock(mutex_);
    failure_ = failed;
    for (;;) {
        idle_.notify_all();
        wake_.wait(lock, [this] { return !queue_.empty() || stop_; });
        if (stop_) break;
        render::LiveRenderer::Settings settings = std::move(queue_.front());
        queue_.pop_front();
        if (!failure_.empty()) continue; // it warms nothing, and the window goes on as without it
        busy_ = true;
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
            ++drawn_;
        } catch (const std::exception& e) {
            lock.lock();
            failure_ = std::string("the cache warmer: ") + e.what();
        }
        busy_ = false;
        validationMessages_ = context->validationMessages();
    }
    lock.unlock();
    renderer.reset();
    images.clear();
}

} // namespace halfway::app
