// GLFW start-up, the window, its surface and the choice of presenter.
#include "app/window/surface.h"

#include <cstdio>
#include <cstdlib>

#include "base/error.h"
#include "present/shm_presenter.h"
#include "present/swapchain_presenter.h"

// Xlib through GLFW's native access, last: its macros would clash with the headers above.
#define GLFW_EXPOSE_NATIVE_X11
#include <GLFW/glfw3native.h>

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

std::optional<PresentPath> parsePresentPath(std::string_view text) {
    if (text == "auto") return PresentPath::Auto;
    if (text == "swapchain") return PresentPath::Swapchain;
    if (text == "shm") return PresentPath::Shm;
    return std::nullopt;
}

namespace {

// Where lavapipe's swapchain shares memory with the server itself (Mesa's wsi_common_x11.c
// does for a software device only when the server has DRI3, Present and MIT-SHM), and paces
// with Present: auto leaves such a display to the swapchain.
bool swapchainSharesMemory(Display* display) {
    int opcode = 0, event = 0, error = 0;
    for (const char* extension : {"DRI3", "Present", "MIT-SHM"})
        if (!XQueryExtension(display, extension, &opcode, &event, &error)) return false;
    return true;
}

} // namespace

std::unique_ptr<present::Presenter> createPresenter(const vk::Context& context, GLFWwindow* window,
                                                    PresenterRequest request) {
    auto log = [&](const std::string& line) {
        if (request.log) request.log(line);
    };
    // This GLFW (3.3) draws through X11 only; glfwGetX11Display is null when it has none.
    Display* display = glfwGetX11Display();
    const bool x11 = display != nullptr;
    const bool cpu = context.cpu();
    bool shm = request.path == PresentPath::Shm;
    if (request.path == PresentPath::Auto) {
        const bool dri3 = x11 && swapchainSharesMemory(display);
        shm = cpu && x11 && !dri3;
        log(std::string("present: auto takes ") + (shm ? "shm" : "the swapchain") + " (" +
            (cpu ? "a CPU device" : "not a CPU device") + ", " +
            (x11 ? (dri3 ? "an X11 display with DRI3, where the swapchain shares memory"
                         : "an X11 display")
                 : "not an X11 display") +
            ")");
    }
    if (shm) {
        if (!x11) throwDevice("--present shm: the window is not on an X11 display");
        try {
            return std::make_unique<present::ShmPresenter>(
                context,
                present::X11Target{.display = DisplayString(display),
                                   .window = glfwGetX11Window(window)},
                request.framesInFlight, request.vsync, request.faults, request.log);
        } catch (const Error& e) {
            if (request.path == PresentPath::Shm || e.code() != ExitCode::NoDevice) throw;
            log(std::string("present: shm cannot present here, the swapchain does: ") + e.what());
        }
    }
    return std::make_unique<present::SwapchainPresenter>(
        context, createSurface(context, window), request.framesInFlight, request.vsync,
        std::move(request.faults), std::move(request.log));
}

} // namespace halfway::app
