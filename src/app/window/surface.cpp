// GLFW start-up, the window, its surface and the swapchain's choice of format, mode and size.
#include "app/window/surface.h"

#include <algorithm>
#include <array>
#include <cstdlib>

#include "base/error.h"

namespace halfway::app {

GlfwSession::GlfwSession() {
    // GLFW names the problem (no DISPLAY, no X server) only through its error callback.
    glfwSetErrorCallback([](int, const char* description) {
        std::fprintf(stderr, "halfway: glfw: %s\n", description);
    });
    const char* display = std::getenv("DISPLAY");
    const char* wayland = std::getenv("WAYLAND_DISPLAY");
    if ((!display || !*display) && (!wayland || !*wayland))
        throwDevice("window: no display (DISPLAY is not set; under no X server, run Xvfb)");
    if (!glfwInit())
        throwDevice("window: cannot open the display \"" + std::string(display ? display : "") +
                    "\"");
    if (!glfwVulkanSupported()) {
        glfwTerminate();
        throwDevice("window: GLFW finds no Vulkan loader");
    }
}

GlfwSession::~GlfwSession() {
    glfwTerminate();
}

std::vector<const char*> GlfwSession::instanceExtensions() const {
    std::uint32_t count = 0;
    const char** names = glfwGetRequiredInstanceExtensions(&count);
    if (!names) throwDevice("window: Vulkan cannot draw to this display (no surface extensions)");
    return {names, names + count};
}

Window createWindow(int width, int height, const char* title) {
    glfwWindowHint(GLFW_CLIENT_API, GLFW_NO_API);
    glfwWindowHint(GLFW_RESIZABLE, GLFW_TRUE);
    Window window(glfwCreateWindow(width, height, title, nullptr, nullptr));
    if (!window) throwDevice("window: glfwCreateWindow failed");
    return window;
}

::vk::raii::SurfaceKHR createSurface(const vk::Context& context, GLFWwindow* window) {
    VkSurfaceKHR raw = VK_NULL_HANDLE;
    if (glfwCreateWindowSurface(*context.instance, window, nullptr, &raw) != VK_SUCCESS)
        throwDevice("window: glfwCreateWindowSurface failed");
    ::vk::raii::SurfaceKHR surface(context.instance, raw);
    if (!context.physicalDevice.getSurfaceSupportKHR(context.queueFamily, *surface))
        throwDevice(std::string(context.properties.deviceName.data()) +
                    " cannot present to this window from its graphics queue");
    return surface;
}

bool isBgra(::vk::Format format) {
    return format == ::vk::Format::eB8G8R8A8Srgb || format == ::vk::Format::eB8G8R8A8Unorm;
}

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

} // namespace halfway::app
