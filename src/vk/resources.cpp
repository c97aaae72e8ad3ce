// Buffer and image creation with dedicated memory.
#include "vk/resources.h"

#include "base/error.h"
#include "base/memory.h"

namespace halfway::vk {
namespace {

// `what` names the buffer or image in the out-of-memory message.
::vk::raii::DeviceMemory allocate(const Context& context, const ::vk::MemoryRequirements& needs,
                                  MemoryUse use, const std::string& what) {
    using Flag = ::vk::MemoryPropertyFlagBits;
    ::vk::MemoryPropertyFlags flags = Flag::eDeviceLocal;
    if (use != MemoryUse::Device) flags = Flag::eHostVisible | Flag::eHostCoherent;
    std::uint32_t type = 0;
    // Cached memory makes reading back several times faster on drivers that distinguish it.
    try {
        type = findMemoryType(context, needs.memoryTypeBits,
                              use == MemoryUse::Readback ? flags | Flag::eHostCached : flags);
    } catch (const Error&) {
        type = findMemoryType(context, needs.memoryTypeBits, flags);
    }
    try {
        return context.device.allocateMemory(
            {.allocationSize = needs.size, .memoryTypeIndex = type});
    } catch (const ::vk::OutOfDeviceMemoryError&) {
        throwOutOfMemory(what, needs.size);
    } catch (const ::vk::OutOfHostMemoryError&) {
        throwOutOfMemory(what, needs.size);
    }
}

} // namespace

Buffer createBuffer(const Context& context, ::vk::DeviceSize size, ::vk::BufferUsageFlags usage,
                    MemoryUse use) {
    Buffer result;
    result.size = size;
    result.buffer = context.device.createBuffer({.size = size, .usage = usage});
    result.memory =
        allocate(context, result.buffer.getMemoryRequirements(), use, "a device buffer");
    result.buffer.bindMemory(*result.memory, 0);
    if (use != MemoryUse::Device) result.mapped = result.memory.mapMemory(0, VK_WHOLE_SIZE);
    return result;
}

void requireFormatFeatures(const std::string& device, ::vk::Format format,
                           ::vk::FormatFeatureFlags available, ::vk::FormatFeatureFlags needed,
                           const std::string& what) {
    const ::vk::FormatFeatureFlags missing = needed & ~available;
    if (missing)
        throwDevice(device + " cannot use " + ::vk::to_string(format) + " for " + what +
                    ": the format lacks the feature(s) " + ::vk::to_string(missing));
}

void requireFormatFeatures(const Context& context, ::vk::Format format,
                           ::vk::FormatFeatureFlags needed, const std::string& what) {
    requireFormatFeatures(context.properties.deviceName.data(), format,
                          context.physicalDevice.getFormatProperties(format).optimalTilingFeatures,
                          needed, what);
}

Image createImage(const Context& context, const ImageDesc& desc) {
    using Usage = ::vk::ImageUsageFlagBits;
    using Feature = ::vk::FormatFeatureFlagBits;
    const std::pair<Usage, Feature> needs[] = {
        {Usage::eTransferSrc, Feature::eTransferSrc},
        {Usage::eTransferDst, Feature::eTransferDst},
        {Usage::eSampled, Feature::eSampledImage},
        {Usage::eStorage, Feature::eStorageImage},
        {Usage::eColorAttachment, Feature::eColorAttachment},
        {Usage::eDepthStencilAttachment, Feature::eDepthStencilAttachment}};
    ::vk::FormatFeatureFlags needed;
    for (const auto& [usage, feature] : needs)
        if (desc.usage & usage) needed |= feature;
    requireFormatFeatures(context, desc.format, needed,
                          "images of usage " + ::vk::to_string(desc.usage));
    Image result;
    result.desc = desc;
    const bool ownViewFormat =
        desc.viewFormat != ::vk::Format::eUndefined && desc.viewFormat != desc.format;
    result.image = context.device.createImage(
        {.flags = desc.flags | (ownViewFormat ? ::vk::ImageCreateFlagBits::eMutableFormat
                                              : ::vk::ImageCreateFlags{}),
         .imageType = ::vk::ImageType::e2D,
         .format = desc.format,
         .extent = {desc.extent.width, desc.extent.height, 1},
         .mipLevels = desc.mipLevels,
         .arrayLayers = 1,
         .samples = ::vk::SampleCountFlagBits::e1,
         .tiling = ::vk::ImageTiling::eOptimal,
         .usage = desc.usage,
         .initialLayout = ::vk::ImageLayout::eUndefined});
    result.memory = allocate(context, result.image.getMemoryRequirements(), MemoryUse::Device,
                             "a " + pixelsText(desc.extent.width, desc.extent.height) + " " +
                                 ::vk::to_string(desc.format) + " image");
    result.image.bindMemory(*result.memory, 0);
    result.view =
        context.device.createImageView({.image = *result.image,
                                        .viewType = ::vk::ImageViewType::e2D,
                                        .format = ownViewFormat ? desc.viewFormat : desc.format,
                                        .subresourceRange = {.aspectMask = desc.aspect,
                                                             .baseMipLevel = 0,
                                                             .levelCount = desc.mipLevels,
                                                             .baseArrayLayer = 0,
                                                             .layerCount = 1}});
    return result;
}

std::uint32_t bytesPerTexel(::vk::Format format) {
    switch (format) {
    case ::vk::Format::eR8G8B8A8Srgb:
    case ::vk::Format::eR8G8B8A8Unorm:
    case ::vk::Format::eB8G8R8A8Srgb:
    case ::vk::Format::eB8G8R8A8Unorm:
        return 4;
    case ::vk::Format::eR16G16B16A16Sfloat:
        return 8;
    case ::vk::Format::eR32G32B32A32Sfloat:
        return 16;
    default:
        throwIo("internal: no texel size for " + ::vk::to_string(format));
    }
}

bool isBgra(::vk::Format format) {
    return format == ::vk::Format::eB8G8R8A8Unorm || format == ::vk::Format::eB8G8R8A8Srgb;
}

} // namespace halfway::vk
