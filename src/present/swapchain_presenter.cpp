// The swapchain presenter: acquire, submit, present and the screenshot copy, over frames in
// flight.
#include "present/swapchain_presenter.h"

#include "base/error.h"
#include "vk/resources.h"

namespace halfway::present {

SwapchainPresenter::SwapchainPresenter(const vk::Context& context, ::vk::raii::SurfaceKHR surface,
                                       int framesInFlight, bool vsync, TestFaults faults, Log log)
    : context_(context), vsync_(vsync), faults_(std::move(faults)), log_(std::move(log)),
      surface_(std::move(surface)) {
    auto cmds = context.device.allocateCommandBuffers(
        {.commandPool = *context.commandPool,
         .level = ::vk::CommandBufferLevel::ePrimary,
         .commandBufferCount = std::uint32_t(framesInFlight)});
    for (auto& cmd : cmds)
        frames_.push_back(
            {std::move(cmd), context.device.createSemaphore({}),
             context.device.createFence({.flags = ::vk::FenceCreateFlagBits::eSignaled})});
}

SwapchainPresenter::~SwapchainPresenter() {
    waitIdleQuietly(context_.device); // the frames in flight still use the sync objects
    if (log_ && !clock_.summary().empty()) log_("swapchain presenter: " + clock_.summary());
}

bool SwapchainPresenter::prepare(::vk::Extent2D framebuffer, bool srgb, bool force) {
    if (!stale_ && !force && srgb == srgb_ && framebuffer == swapchain_.extent) return false;
    // The frames in flight still use the old swapchain's images.
    context_.device.waitIdle();
    Swapchain old = std::move(swapchain_);
    swapchain_ = createSwapchain(context_, surface_,
                                 {.extent = framebuffer, .srgb = srgb, .vsync = vsync_}, &old);
    srgb_ = srgb;
    stale_ = false;
    if (log_)
        log_("swapchain presenter: " + std::to_string(swapchain_.extent.width) + "x" +
             std::to_string(swapchain_.extent.height) + " " + ::vk::to_string(swapchain_.format) +
             ", " + std::to_string(swapchain_.images.size()) + " images");
    return true;
}

std::optional<Frame> SwapchainPresenter::begin(int number, bool screenshot) {
    if (screenshot) {
        const std::size_t bytes =
            std::size_t(swapchain_.extent.width) * swapchain_.extent.height * 4;
        if (!shotBuffer_ || shotBuffer_->size != bytes) {
            context_.device.waitIdle(); // an earlier screenshot frame may still copy into it
            shotBuffer_.reset();
            shotBuffer_ = vk::createBuffer(context_, bytes, ::vk::BufferUsageFlagBits::eTransferDst,
                                           vk::MemoryUse::Readback);
        }
    }
    const int slot = number % int(frames_.size());
    FrameSync& f = frames_[std::size_t(slot)];
    clock_.mark();
    vk::waitFrame(context_, f.done);
    clock_.lap(Fence);
    // The test faults stand in for the acquire's own results: before it, as nothing is acquired.
    if (faults_.outOfDateAt.erase(number) > 0) {
        stale_ = true;
        return std::nullopt;
    }
    if (number == faults_.acquireErrorAt)
        throw ::vk::SurfaceLostKHRError(
            "vk::SwapchainKHR::acquireNextImage (--test-faults acquire-error)");
    std::uint32_t index = 0;
    try {
        auto [result, acquired] = swapchain_.swapchain.acquireNextImage(UINT64_MAX, *f.acquired);
        index = acquired;
        if (result == ::vk::Result::eSuboptimalKHR) stale_ = true; // after this frame
    } catch (const ::vk::OutOfDateKHRError&) {
        stale_ = true;
        return std::nullopt;
    }
    clock_.lap(Acquire);
    context_.device.resetFences(*f.done);
    f.cmd.reset();
    f.cmd.begin({.flags = ::vk::CommandBufferUsageFlagBits::eOneTimeSubmit});
    return Frame{.cmd = f.cmd,
                 .slot = slot,
                 .image = index,
                 .target = {swapchain_.images[index], *swapchain_.views[index]},
                 .after = screenshot ? vk::ImageState::TransferSrc : vk::ImageState::Present,
                 .screenshot = screenshot};
}

void SwapchainPresenter::present(const Frame& frame) {
    const FrameSync& f = frames_[std::size_t(frame.slot)];
    const auto& cmd = frame.cmd;
    const ::vk::Image image = frame.target.image;
    if (frame.screenshot) { // a copy, not a blit: the codes exactly as presented
        cmd.copyImageToBuffer(
            image, ::vk::ImageLayout::eTransferSrcOptimal, *shotBuffer_->buffer,
            ::vk::BufferImageCopy{
                .imageSubresource = {.aspectMask = ::vk::ImageAspectFlagBits::eColor,
                                     .layerCount = 1},
                .imageExtent = {swapchain_.extent.width, swapchain_.extent.height, 1}});
        vk::imageBarrier(cmd, image, vk::ImageState::TransferSrc, vk::ImageState::Present);
        vk::memoryBarrier(cmd, vk::MemoryState::TransferWrite, vk::MemoryState::HostRead);
        shotSlot_ = frame.slot;
    }
    cmd.end();
    clock_.lap(Record);
    const std::uint32_t index = frame.image;
    const ::vk::SemaphoreSubmitInfo wait{.semaphore = *f.acquired,
                                         .stageMask = vk::kAcquireWaitStages};
    // Signalled once everything, the transition to the present layout included, is done.
    const ::vk::SemaphoreSubmitInfo signal{.semaphore = *swapchain_.rendered[index],
                                           .stageMask = ::vk::PipelineStageFlagBits2::eAllCommands};
    const ::vk::CommandBufferSubmitInfo cmdInfo{.commandBuffer = *cmd};
    context_.queue.submit2(::vk::SubmitInfo2{.waitSemaphoreInfoCount = 1,
                                             .pWaitSemaphoreInfos = &wait,
                                             .commandBufferInfoCount = 1,
                                             .pCommandBufferInfos = &cmdInfo,
                                             .signalSemaphoreInfoCount = 1,
                                             .pSignalSemaphoreInfos = &signal},
                           *f.done);
    clock_.lap(Submit);
    try {
        const ::vk::SwapchainKHR handle = *swapchain_.swapchain;
        const ::vk::Semaphore rendered = *swapchain_.rendered[index];
        if (context_.queue.presentKHR({.waitSemaphoreCount = 1,
                                       .pWaitSemaphores = &rendered,
                                       .swapchainCount = 1,
                                       .pSwapchains = &handle,
                                       .pImageIndices = &index}) == ::vk::Result::eSuboptimalKHR)
            stale_ = true;
    } catch (const ::vk::OutOfDateKHRError&) {
        stale_ = true;
    }
    clock_.lap(QueuePresent);
    clock_.endFrame();
}

image::Image8 SwapchainPresenter::screenshot() {
    if (shotSlot_ < 0) throw std::logic_error("presenter: no screenshot frame");
    const FrameSync& f = frames_[std::size_t(shotSlot_)];
    vk::waitFrame(context_, f.done);
    const int w = int(swapchain_.extent.width), h = int(swapchain_.extent.height);
    image::Image8 codes{w, h, std::vector<std::uint8_t>(std::size_t(w) * h * 4)};
    const auto* bytes = static_cast<const std::uint8_t*>(shotBuffer_->mapped);
    const bool bgra = vk::isBgra(swapchain_.format);
    for (std::size_t p = 0; p < std::size_t(w) * h; ++p)
        for (int c = 0; c < 4; ++c)
            codes.rgba[p * 4 + c] = bytes[p * 4 + (bgra && c < 3 ? 2 - c : c)];
    return codes;
}

} // namespace halfway::present
