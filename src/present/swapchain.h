// The swapchain that presents the renderer's frames: its images, views and present semaphores.
#pragma once

#include <vector>

#include "vk/context.h"

namespace halfway::present {

struct Swapchain {
    ::vk::raii::SwapchainKHR swapchain{nullptr};
    ::vk::Format format = ::vk::Format::eUndefined;
    ::vk::Extent2D extent{};
    std::vector<::vk::Image> images;
    std::vector<::vk::raii::ImageView> views;
    // One per image: a present waits on it, and only the next acquire of the same image proves
    // that wait is over, so it cannot belong to a frame in flight.
    std::vector<::vk::raii::Semaphore> rendered;
};

struct SwapchainRequest {
    ::vk::Extent2D extent; // the framebuffer's, used when the surface leaves it to us
    bool srgb = false;     // an sRGB format (the hardware encodes) or UNORM (codes as written)
    bool vsync = true;     // FIFO, else MAILBOX or IMMEDIATE
};

// A new swapchain; `old` (may be empty) is retired into it. The caller waits for the device to
// be idle first.
Swapchain createSwapchain(const vk::Context& context, const ::vk::raii::SurfaceKHR& surface,
                          const SwapchainRequest& request, Swapchain* old);

} // namespace halfway::present
