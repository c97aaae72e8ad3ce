// GLFW start-up, the window and its surface.
#include "app/window/surface.h"

#include <cstdio>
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

} // namespace halfway::app
