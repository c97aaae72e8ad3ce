// Command submission and barriers: every barrier in halfway goes through this table.
#include "vk/commands.h"

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "base/error.h"

namespace halfway::vk {
namespace {

using Stage = ::vk::PipelineStageFlagBits2;
using Access = ::vk::AccessFlagBits2;
using Layout = ::vk::ImageLayout;

struct Usage {
    ::vk::PipelineStageFlags2 stage;
    ::vk::AccessFlags2 access;
    Layout layout;
};

Usage usageOf(ImageState state) {
    switch (state) {
    case ImageState::Undefined:
        return {Stage::eNone, Access::eNone, Layout::eUndefined};
    case ImageState::TransferSrc:
        return {Stage::eAllTransfer, Access::eTransferRead, Layout::eTransferSrcOptimal};
    case ImageState::TransferDst:
        return {Stage::eAllTransfer, Access::eTransferWrite, Layout::eTransferDstOptimal};
    case ImageState::ColorAttachment:
        return {Stage::eColorAttachmentOutput,
                Access::eColorAttachmentWrite | Access::eColorAttachmentRead,
                Layout::eColorAttachmentOptimal};
    case ImageState::DepthAttachment:
        return {Stage::eEarlyFragmentTests | Stage::eLateFragmentTests,
                Access::eDepthStencilAttachmentWrite | Access::eDepthStencilAttachmentRead,
                Layout::eDepthAttachmentOptimal};
    case ImageState::FragmentSampled:
        return {Stage::eFragmentShader, Access::eShaderSampledRead, Layout::eShaderReadOnlyOptimal};
    case ImageState::ComputeSampled:
        return {Stage::eComputeShader, Access::eShaderSampledRead, Layout::eShaderReadOnlyOptimal};
    case ImageState::Present:
        return {Stage::eNone, Access::eNone, Layout::ePresentSrcKHR};
    case ImageState::HostRead:
        return {Stage::eHost, Access::eHostRead, Layout::eGeneral};
    case ImageState::Acquired:
        return {kAcquireWaitStages, Access::eNone, Layout::eUndefined};
    }
    return {};
}

Usage usageOf(MemoryState state) {
    switch (state) {
    case MemoryState::TransferWrite:
        return {Stage::eAllTransfer, Access::eTransferWrite, Layout::eUndefined};
    case MemoryState::TransferRead:
        return {Stage::eAllTransfer, Access::eTransferRead, Layout::eUndefined};
    case MemoryState::ComputeWrite:
        return {Stage::eComputeShader, Access::eShaderStorageWrite, Layout::eUndefined};
    case MemoryState::ComputeRead:
        return {Stage::eComputeShader, Access::eShaderStorageRead, Layout::eUndefined};
    case MemoryState::HostRead:
        return {Stage::eHost, Access::eHostRead, Layout::eUndefined};
    }
    return {};
}

} // namespace

void waitFrame(const Context& context, const ::vk::raii::Fence& fence) {
    const double seconds = context.frameTimeoutSeconds;
    const std::uint64_t ns = seconds > 0 ? std::uint64_t(std::min(seconds, 1e9) * 1e9) : UINT64_MAX;
    ::vk::Result result = context.device.waitForFences(*fence, true, ns);
    if (result == ::vk::Result::eTimeout && context.frameOverdue) {
        context.frameOverdue();
        result =
            context.device.waitForFences(*fence, true, std::uint64_t(kFrameOverdueSeconds * 1e9));
    }
    if (result == ::vk::Result::eSuccess) return;
    if (result != ::vk::Result::eTimeout)
        throw ::vk::SystemError(::vk::make_error_code(result), "vkWaitForFences");
    const std::string cause =
        context.frameTimeoutCause.empty() ? "the frame" : context.frameTimeoutCause;
    std::fprintf(stderr,
                 "halfway: %s did not finish a frame within %g s (--timeout): it may loop for "
                 "ever; nothing was written\n",
                 cause.c_str(), seconds);
    std::fflush(stderr);
    std::_Exit(int(ExitCode::Timeout));
}

void submitAndWait(const Context& context,
                   const std::function<void(const ::vk::raii::CommandBuffer&)>& record) {
    ::vk::raii::CommandBuffers buffers(context.device, {.commandPool = *context.commandPool,
                                                        .level = ::vk::CommandBufferLevel::ePrimary,
                                                        .commandBufferCount = 1});
    auto& cmd = buffers.front();
    cmd.begin({.flags = ::vk::CommandBufferUsageFlagBits::eOneTimeSubmit});
    record(cmd);
    cmd.end();
    auto fence = context.device.createFence({});
    ::vk::CommandBufferSubmitInfo cmdInfo{.commandBuffer = *cmd};
    context.queue.submit2(
        ::vk::SubmitInfo2{.commandBufferInfoCount = 1, .pCommandBufferInfos = &cmdInfo}, *fence);
    waitFrame(context, fence);
}

void imageBarrier(const ::vk::raii::CommandBuffer& cmd, ::vk::Image image, ImageState from,
                  ImageState to, ::vk::ImageAspectFlags aspect, MipRange mips) {
    Usage src = usageOf(from), dst = usageOf(to);
    ::vk::ImageMemoryBarrier2 barrier{.srcStageMask = src.stage,
                                      .srcAccessMask = src.access,
                                      .dstStageMask = dst.stage,
                                      .dstAccessMask = dst.access,
                                      .oldLayout = src.layout,
                                      .newLayout = dst.layout,
                                      .srcQueueFamilyIndex = VK_QUEUE_FAMILY_IGNORED,
                                      .dstQueueFamilyIndex = VK_QUEUE_FAMILY_IGNORED,
                                      .image = image,
                                      .subresourceRange = {.aspectMask = aspect,
                                                           .baseMipLevel = mips.base,
                                                           .levelCount = mips.count,
                                                           .baseArrayLayer = 0,
                                                           .layerCount = 1}};
    cmd.pipelineBarrier2({.imageMemoryBarrierCount = 1, .pImageMemoryBarriers = &barrier});
}

void memoryBarrier(const ::vk::raii::CommandBuffer& cmd, MemoryState from, MemoryState to) {
    Usage src = usageOf(from), dst = usageOf(to);
    ::vk::MemoryBarrier2 barrier{.srcStageMask = src.stage,
                                 .srcAccessMask = src.access,
                                 .dstStageMask = dst.stage,
                                 .dstAccessMask = dst.access};
    cmd.pipelineBarrier2({.memoryBarrierCount = 1, .pMemoryBarriers = &barrier});
}

} // namespace halfway::vk
