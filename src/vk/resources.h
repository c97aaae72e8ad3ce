// Buffers and images with their own memory (halfway allocates a handful, so one allocation each).
#pragma once

#include <string>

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
    // The view's format where it differs from the image's (a mutable-format image, e.g. a UNORM
    // view of sRGB texels); undefined: the image's own.
    ::vk::Format viewFormat = ::vk::Format::eUndefined;
    ::vk::ImageCreateFlags flags{}; // e.g. eMutableFormat for a second view in another format
};

struct Image {
    ::vk::raii::Image image{nullptr};
    ::vk::raii::DeviceMemory memory{nullptr};
    ::vk::raii::ImageView view{nullptr};
    ImageDesc desc;
};

// Checks first that the device offers the format features the usage needs (throws
// requireFormatFeatures' error when not).
Image createImage(const Context& context, const ImageDesc& desc);

// Throws Error(NoDevice) naming the device, the format, what needs it and each feature of
// `needed` that the format's optimal-tiling features lack.
void requireFormatFeatures(const Context& context, ::vk::Format format,
                           ::vk::FormatFeatureFlags needed, const std::string& what);
// The same check against a given feature set (`available`).
void requireFormatFeatures(const std::string& device, ::vk::Format format,
                           ::vk::FormatFeatureFlags available, ::vk::FormatFeatureFlags needed,
                           const std::string& what);

// Bytes per texel of the few formats halfway reads back or uploads.
std::uint32_t bytesPerTexel(::vk::Format format);
// Whether a 4-byte colour format stores its bytes B, G, R, A (a swapchain's): what is read back
// of it is swapped into R, G, B, A.
bool isBgra(::vk::Format format);

} // namespace halfway::vk
