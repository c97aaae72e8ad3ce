// The GLFW window, its Vulkan surface and the swapchain that presents the renderer's frames.
#pragma once

#include <memory>
#include <vector>

#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>

#include "vk/context.h"

namespace halfway::app {

// glfwInit/glfwTerminate for the lifetime of the object; throws (exit 3) without a display.
struct GlfwSession {
    GlfwSession();
    ~GlfwSession();
    GlfwSession(const GlfwSession&) = delete;
    GlfwSession& operator=(const GlfwSession&) = delete;
    // The instance extensions a surface needs.
    std::vector<const char*> instanceExtensions() const;
};

struct WindowDeleter {
    void operator()(GLFWwindow* window) const { glfwDestroyWindow(window); }
};
using Window = std::unique_ptr<GLFWwindow, WindowDeleter>;

// Resizable, no client API (Vulkan draws into it).
Window createWindow(int width, int height, const char* title);

// Throws (exit 3) when the device's queue cannot present to it.
::vk::raii::SurfaceKHR createSurface(const vk::Context& context, GLFWwindow* window);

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

// Whether a swapchain format stores B, G, R, A bytes (screenshots swap them back).
bool isBgra(::vk::Format format);

} // namespace halfway::app
