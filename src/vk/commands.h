// One-shot command submission and the barrier helper with named resource states.
#pragma once

#include <functional>

#include "vk/context.h"

namespace halfway::vk {

// Records into a fresh primary command buffer, submits it and waits for it to finish.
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
    ComputeStorageRead,
    ComputeStorageWrite,
    Present,
};

struct MipRange {
    std::uint32_t base = 0;
    std::uint32_t count = VK_REMAINING_MIP_LEVELS;
};

void imageBarrier(const ::vk::raii::CommandBuffer& cmd, ::vk::Image image, ImageState from,
                  ImageState to, ::vk::ImageAspectFlags aspect = ::vk::ImageAspectFlagBits::eColor,
                  MipRange mips = {});

// What a buffer's memory is used for, for global memory barriers.
enum class MemoryState {
    HostWrite,
    TransferWrite,
    TransferRead,
    ComputeWrite,
    ComputeRead,
    HostRead,
    UniformRead
};

void memoryBarrier(const ::vk::raii::CommandBuffer& cmd, MemoryState from, MemoryState to);

} // namespace halfway::vk
