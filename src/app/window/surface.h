// The GLFW window and its Vulkan surface (handed to present::Presenter).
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

} // namespace halfway::app
