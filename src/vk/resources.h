// Buffers and images with their own memory (halfway allocates a handful, so one allocation each).
#pragma once

#include "vk/context.h"

namespace halfway::vk {

// Host-visible buffers stay mapped for their whole life; freeing the memory unmaps it.
struct Buffer {
    ::vk::raii::Buffer buffer{nullptr};
    ::vk::raii::DeviceMemory memory{nullptr};
    void* mapped = nullptr;
    ::vk::DeviceSize size = 0;
};

enum class MemoryUse { Device, Upload, Readback };

Buffer createBuffer(const Context& context, ::vk::DeviceSize size, ::vk::BufferUsageFlags usage,
                    MemoryUse use);

struct ImageDesc {
    ::vk::Format format = ::vk::Format::eUndefined;
    ::vk::Extent2D extent{};
    std::uint32_t mipLevels = 1;
    ::vk::ImageUsageFlags usage{};
    ::vk::ImageAspectFlags aspect = ::vk::ImageAspectFlagBits::eColor;
};

struct Image {
    ::vk::raii::Image image{nullptr};
    ::vk::raii::DeviceMemory memory{nullptr};
    ::vk::raii::ImageView view{nullptr};
    ImageDesc desc;
};

Image createImage(const Context& context, const ImageDesc& desc);

// Bytes per texel of the few formats halfway reads back or uploads.
std::uint32_t bytesPerTexel(::vk::Format format);

} // namespace halfway::vk
