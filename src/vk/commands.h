// One-shot command submission and the barrier helper with named resource states.
#pragma once

#include <functional>

#include "vk/context.h"

namespace halfway::vk {

// Records into a fresh primary command buffer, submits it and waits for it to finish.
// Waits for a frame's fence up to the context's frameTimeoutSeconds. Past it the frame is taken
// to never end (a shader stuck in a loop): the process says so on stderr and exits with
// ExitCode::Timeout at once, without unwinding, since every destructor from here up would wait
// for the device that will not finish (and on a GPU may be lost).
// With context.frameOverdue, the frame is first waited for up to kFrameOverdueSeconds more.
void waitFrame(const Context& context, const ::vk::raii::Fence& fence);
inline constexpr double kFrameOverdueSeconds = 60;

void submitAndWait(const Context& context,
                   const std::function<void(const ::vk::raii::CommandBuffer&)>& record);

// What an image is used for; each names its stage, access and layout (synchronization2).
enum class ImageState {
    Undefined,
    TransferSrc,
    TransferDst,
    ColorAttachment,
    DepthAttachment,
    FragmentSampled,
    ComputeSampled,
    Present,
    // Read by the host once the frame's fence signals: a linear image over host memory.
    HostRead,
    // A swapchain image just acquired, contents discarded: its stages are the ones the acquire
    // semaphore is waited at (kAcquireWaitStages), so a transition from it waits for the image.
    Acquired,
};

// Where a frame waits for its acquired swapchain image: before its first write to it, by the
// forward pass or by the copy of the compute pass's codes.
inline constexpr ::vk::PipelineStageFlags2 kAcquireWaitStages =
    ::vk::PipelineStageFlagBits2::eColorAttachmentOutput |
    ::vk::PipelineStageFlagBits2::eAllTransfer;

struct MipRange {
    std::uint32_t base = 0;
    std::uint32_t count = VK_REMAINING_MIP_LEVELS;
};

void imageBarrier(const ::vk::raii::CommandBuffer& cmd, ::vk::Image image, ImageState from,
                  ImageState to, ::vk::ImageAspectFlags aspect = ::vk::ImageAspectFlagBits::eColor,
                  MipRange mips = {});

// What a buffer's memory is used for, for global memory barriers.
enum class MemoryState { TransferWrite, TransferRead, ComputeWrite, ComputeRead, HostRead };

void memoryBarrier(const ::vk::raii::CommandBuffer& cmd, MemoryState from, MemoryState to);

} // namespace halfway::vk
