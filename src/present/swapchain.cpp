// The swapchain's choice of format, present mode and size.
#include "present/swapchain.h"

#include <algorithm>
#include <array>

#include "base/error.h"

namespace halfway::present {

Swapchain createSwapchain(const vk::Context& context, const ::vk::raii::SurfaceKHR& surface,
                          const SwapchainRequest& request, Swapchain* old) {
    const auto& gpu = context.physicalDevice;
    const auto caps = gpu.getSurfaceCapabilitiesKHR(*surface);
    // Only 8-bit formats whose codes the renderer's passes produce exactly.
    const std::array<::vk::Format, 2> wanted =
        request.srgb ? std::array{::vk::Format::eB8G8R8A8Srgb, ::vk::Format::eR8G8B8A8Srgb}
                     : std::array{::vk::Format::eB8G8R8A8Unorm, ::vk::Format::eR8G8B8A8Unorm};
    ::vk::Format format = ::vk::Format::eUndefined;
    for (const auto& offered : gpu.getSurfaceFormatsKHR(*surface))
        for (auto w : wanted)
            if (offered.format == w && offered.colorSpace == ::vk::ColorSpaceKHR::eSrgbNonlinear &&
                format == ::vk::Format::eUndefined)
                format = w;
    if (format == ::vk::Format::eUndefined)
        throwDevice(std::string("window: the surface offers no 8-bit ") +
                    (request.srgb ? "sRGB" : "UNORM") + " BGRA/RGBA format");

    ::vk::PresentModeKHR mode = ::vk::PresentModeKHR::eFifo; // always offered
    if (!request.vsync) {
        auto modes = gpu.getSurfacePresentModesKHR(*surface);
        for (auto m : {::vk::PresentModeKHR::eImmediate, ::vk::PresentModeKHR::eMailbox})
            if (std::find(modes.begin(), modes.end(), m) != modes.end()) mode = m;
    }
    ::vk::Extent2D extent = caps.currentExtent;
    if (extent.width == UINT32_MAX) // the surface takes the swapchain's size
        extent =
            ::vk::Extent2D{.width = std::clamp(request.extent.width, caps.minImageExtent.width,
                                               caps.maxImageExtent.width),
                           .height = std::clamp(request.extent.height, caps.minImageExtent.height,
                                                caps.maxImageExtent.height)};
    std::uint32_t count = caps.minImageCount + 1;
    if (caps.maxImageCount) count = std::min(count, caps.maxImageCount);
    using Usage = ::vk::ImageUsageFlagBits;
    // Transfer dst: compute's codes are copied in; transfer src: screenshots are copied out.
    const ::vk::ImageUsageFlags usage =
        Usage::eColorAttachment | Usage::eTransferDst | Usage::eTransferSrc;
    if ((caps.supportedUsageFlags & usage) != usage)
        throwDevice("window: swapchain images cannot be " + ::vk::to_string(usage));

    Swapchain s{.format = format, .extent = extent};
    s.swapchain = context.device.createSwapchainKHR(
        {.surface = *surface,
         .minImageCount = count,
         .imageFormat = format,
         .imageColorSpace = ::vk::ColorSpaceKHR::eSrgbNonlinear,
         .imageExtent = extent,
         .imageArrayLayers = 1,
         .imageUsage = usage,
         .imageSharingMode = ::vk::SharingMode::eExclusive,
         .preTransform = caps.currentTransform,
         .compositeAlpha = ::vk::CompositeAlphaFlagBitsKHR::eOpaque,
         .presentMode = mode,
         .clipped = true,
         .oldSwapchain = old && *old->swapchain ? *old->swapchain : ::vk::SwapchainKHR{}});
    s.images = s.swapchain.getImages();
    for (auto image : s.images) {
        s.views.push_back(context.device.createImageView(
            {.image = image,
             .viewType = ::vk::ImageViewType::e2D,
             .format = format,
             .subresourceRange = {.aspectMask = ::vk::ImageAspectFlagBits::eColor,
                                  .levelCount = 1,
                                  .layerCount = 1}}));
        s.rendered.push_back(context.device.createSemaphore({}));
    }
    return s;
}

} // namespace halfway::present
