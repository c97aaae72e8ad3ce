// The Vulkan instance, the chosen physical device, its logical device and queue, and the
// validation layer's messenger.
#pragma once

#include <atomic>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <vulkan/vulkan_raii.hpp>

namespace halfway::vk {

struct ContextOptions {
    std::string deviceName;  // first device whose name contains this; empty: the first usable
    bool validation = false; // Khronos validation layer + messenger
    std::vector<const char*> instanceExtensions; // e.g. the window's surface extensions
    bool swapchain = false;                      // enable VK_KHR_swapchain on the device
    // Enable VK_EXT_external_memory_host where the device offers it (a window presenting from
    // memory it shares with the X server); Context::hostMemoryImport says whether it did.
    bool hostMemoryImport = false;
};

struct DeviceInfo {
    std::string name;
    std::string type;
    std::string driver;
    std::uint32_t apiVersion = 0;
    bool usable = false;
    std::string missing; // why it is not usable
};

// Validation messages seen so far; the messenger's callback counts into it. Heap-allocated so
// its address stays fixed for the callback while Context moves.
struct ValidationLog {
    std::atomic<int> messages{0};
};

// Members in creation order: destruction runs bottom-up, the device before the instance.
struct Context {
    ::vk::raii::Context loader;
    ::vk::raii::Instance instance{nullptr};
    std::unique_ptr<ValidationLog> validationLog = std::make_unique<ValidationLog>();
    ::vk::raii::DebugUtilsMessengerEXT messenger{nullptr};
    ::vk::raii::PhysicalDevice physicalDevice{nullptr};
    ::vk::PhysicalDeviceProperties properties{};
    std::uint32_t queueFamily = 0;
    bool hostMemoryImport = false; // VK_EXT_external_memory_host is enabled
    ::vk::raii::Device device{nullptr};
    ::vk::raii::Queue queue{nullptr};
    ::vk::raii::CommandPool commandPool{nullptr};
    ::vk::raii::PipelineCache pipelineCache{nullptr};
    // How long waitFrame() waits for a frame (0: for ever), and what it names when it gives
    // up (a learner's shader: "the shader my.frag").
    double frameTimeoutSeconds = 0;
    std::string frameTimeoutCause;
    // Set by a window or a check that can go on without the frame's shader: a frame past
    // frameTimeoutSeconds calls it (on the waiting thread) and is waited for up to
    // kFrameOverdueSeconds more, since a CPU device ends any shader (llvmpipe stops its loops);
    // only past that does waitFrame give up as without it.
    std::function<void()> frameOverdue;

    int validationMessages() const { return validationLog->messages.load(); }
    // A CPU device (lavapipe): its frames and every other thread share the same cores.
    bool cpu() const { return properties.deviceType == ::vk::PhysicalDeviceType::eCpu; }
};

// Creates everything above; throws halfway::Error(NoDevice) naming the missing piece when no
// device qualifies (Vulkan 1.3, dynamicRendering, synchronization2, maintenance4, the formats).
Context createContext(const ContextOptions& options);

// Every physical device with whether halfway can use it (for `halfway devices`).
std::vector<DeviceInfo> listDevices();
// One device's name, type, driver and Vulkan version, and whether halfway can use it.
DeviceInfo describeDevice(const ::vk::raii::PhysicalDevice& device);
// "1.3.255": a Vulkan version as people write it.
std::string versionString(std::uint32_t version);

// Memory type index with the flags; throws if none.
std::uint32_t findMemoryType(const Context& context, std::uint32_t typeBits,
                             ::vk::MemoryPropertyFlags flags);

} // namespace halfway::vk
