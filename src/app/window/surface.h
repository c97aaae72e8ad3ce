// The GLFW window, and the presenter that shows frames in it: a Vulkan surface's swapchain, or
// shared memory put into the X11 window.
#pragma once

#include <memory>
#include <optional>
#include <string_view>
#include <vector>

#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>

#include "present/presenter.h"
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

// --present: auto takes shared memory for a CPU device on an X11 display without DRI3 (lavapipe's
// swapchain there sends every frame down the X socket, waiting for each), the swapchain anywhere
// else (a GPU; a server with DRI3, where lavapipe shares memory itself).
enum class PresentPath { Auto, Swapchain, Shm };
std::optional<PresentPath> parsePresentPath(std::string_view text);

struct PresenterRequest {
    PresentPath path = PresentPath::Auto;
    int framesInFlight = 2;
    bool vsync = true;
    present::TestFaults faults;
    present::Log log; // --verbose: which presenter, and why
};
// Throws (exit 3) when shm is asked for where it cannot work (not X11, no host-memory import,
// an unusual visual); auto then takes the swapchain and logs why.
std::unique_ptr<present::Presenter> createPresenter(const vk::Context& context, GLFWwindow* window,
                                                    PresenterRequest request);

} // namespace halfway::app
