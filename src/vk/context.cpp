// Instance and device creation, device selection by name and capability, and the validation
// messenger that reports each message as "halfway: validation: ...".
#include "vk/context.h"

#include <cstdio>
#include <cstring>

#include "base/error.h"

namespace halfway::vk {

std::string versionString(std::uint32_t v) {
    return std::to_string(VK_API_VERSION_MAJOR(v)) + "." + std::to_string(VK_API_VERSION_MINOR(v)) +
           "." + std::to_string(VK_API_VERSION_PATCH(v));
}

namespace {

constexpr const char* kValidationLayer = "VK_LAYER_KHRONOS_validation";

VKAPI_ATTR VkBool32 VKAPI_CALL onValidationMessage(VkDebugUtilsMessageSeverityFlagBitsEXT,
                                                   VkDebugUtilsMessageTypeFlagsEXT,
                                                   const VkDebugUtilsMessengerCallbackDataEXT* data,
                                                   void* user) {
    static_cast<ValidationLog*>(user)->messages++;
    std::fprintf(stderr, "halfway: validation: %s\n", data->pMessage);
    return VK_FALSE;
}

// The formats and their features that some halfway pipeline relies on.
struct FormatNeed {
    ::vk::Format format;
    ::vk::FormatFeatureFlags optimal;
    const char* what;
};
const FormatNeed kFormatNeeds[] = {
    {::vk::Format::eR8G8B8A8Srgb,
     ::vk::FormatFeatureFlagBits::eColorAttachment | ::vk::FormatFeatureFlagBits::eSampledImage |
         ::vk::FormatFeatureFlagBits::eSampledImageFilterLinear |
         ::vk::FormatFeatureFlagBits::eBlitSrc | ::vk::FormatFeatureFlagBits::eBlitDst,
     "R8G8B8A8_SRGB attachments and textures"},
    {::vk::Format::eR8G8B8A8Unorm,
     ::vk::FormatFeatureFlagBits::eColorAttachment | ::vk::FormatFeatureFlagBits::eSampledImage |
         ::vk::FormatFeatureFlagBits::eBlitSrc | ::vk::FormatFeatureFlagBits::eBlitDst,
     "R8G8B8A8_UNORM attachments and textures"},
    {::vk::Format::eR32G32B32A32Sfloat, ::vk::FormatFeatureFlagBits::eColorAttachment,
     "R32G32B32A32_SFLOAT attachments (linear radiance)"},
    {::vk::Format::eD32Sfloat, ::vk::FormatFeatureFlagBits::eDepthStencilAttachment,
     "D32_SFLOAT depth"},
};

std::optional<std::uint32_t> graphicsComputeFamily(const ::vk::raii::PhysicalDevice& device) {
    auto families = device.getQueueFamilyProperties();
    for (std::uint32_t i = 0; i < families.size(); ++i) {
        auto flags = families[i].queueFlags;
        if ((flags & ::vk::QueueFlagBits::eGraphics) && (flags & ::vk::QueueFlagBits::eCompute))
            return i;
    }
    return std::nullopt;
}

// Empty when halfway can use the device, else what it lacks.
std::string missingCapability(const ::vk::raii::PhysicalDevice& device) {
    auto properties = device.getProperties();
    if (properties.apiVersion < VK_API_VERSION_1_3)
        return "Vulkan 1.3 (the device has " + versionString(properties.apiVersion) + ")";
    auto chain =
        device.getFeatures2<::vk::PhysicalDeviceFeatures2, ::vk::PhysicalDeviceVulkan13Features>();
    const auto& f13 = chain.get<::vk::PhysicalDeviceVulkan13Features>();
    if (!f13.dynamicRendering) return "the dynamicRendering feature";
    if (!f13.synchronization2) return "the synchronization2 feature";
    // Relaxed interface matching (a variant may not read every vertex output) and
    // specialization-constant workgroup sizes (LocalSizeId).
    if (!f13.maintenance4) return "the maintenance4 feature";
    if (!graphicsComputeFamily(device)) return "a queue family with graphics and compute";
    for (const auto& need : kFormatNeeds) {
        auto features = device.getFormatProperties(need.format).optimalTilingFeatures;
        if ((features & need.optimal) != need.optimal) return need.what;
    }
    return {};
}

::vk::raii::Instance makeInstance(const ::vk::raii::Context& loader,
                                  const ContextOptions& options) {
    std::vector<const char*> layers;
    std::vector<const char*> extensions = options.instanceExtensions;
    if (options.validation) {
        bool found = false;
        for (const auto& layer : loader.enumerateInstanceLayerProperties())
            found = found || std::strcmp(layer.layerName, kValidationLayer) == 0;
        if (!found)
            throwIo(std::string("HALFWAY_VALIDATION=1 but ") + kValidationLayer +
                    " is not installed (Debian: vulkan-validationlayers)");
        layers.push_back(kValidationLayer);
        extensions.push_back(VK_EXT_DEBUG_UTILS_EXTENSION_NAME);
    }
    ::vk::ApplicationInfo app{.pApplicationName = "halfway",
                              .applicationVersion = 1,
                              .pEngineName = "halfway",
                              .engineVersion = 1,
                              .apiVersion = VK_API_VERSION_1_3};
    // Synchronization validation catches the hazards the core checks cannot see.
    const ::vk::ValidationFeatureEnableEXT enables[] = {
        ::vk::ValidationFeatureEnableEXT::eSynchronizationValidation};
    ::vk::ValidationFeaturesEXT validationFeatures{.enabledValidationFeatureCount = 1,
                                                   .pEnabledValidationFeatures = enables};
    ::vk::InstanceCreateInfo info{.pNext = options.validation ? &validationFeatures : nullptr,
                                  .pApplicationInfo = &app,
                                  .enabledLayerCount = static_cast<std::uint32_t>(layers.size()),
                                  .ppEnabledLayerNames = layers.data(),
                                  .enabledExtensionCount =
                                      static_cast<std::uint32_t>(extensions.size()),
                                  .ppEnabledExtensionNames = extensions.data()};
    return ::vk::raii::Instance(loader, info);
}

} // namespace

Context createContext(const ContextOptions& options) {
    Context context;
    context.instance = makeInstance(context.loader, options);
    if (options.validation) {
        using Severity = ::vk::DebugUtilsMessageSeverityFlagBitsEXT;
        using Type = ::vk::DebugUtilsMessageTypeFlagBitsEXT;
        context.messenger = context.instance.createDebugUtilsMessengerEXT(
            {.messageSeverity = Severity::eWarning | Severity::eError,
             .messageType = Type::eGeneral | Type::eValidation | Type::ePerformance,
             .pfnUserCallback = &onValidationMessage,
             .pUserData = context.validationLog.get()});
    }

    ::vk::raii::PhysicalDevices devices(context.instance);
    std::string rejected;
    for (auto& device : devices) {
        std::string name = device.getProperties().deviceName.data();
        if (!options.deviceName.empty() && name.find(options.deviceName) == std::string::npos)
            continue;
        std::string missing = missingCapability(device);
        if (!missing.empty()) {
            rejected += (rejected.empty() ? "" : "; ") + name + " lacks " + missing;
            continue;
        }
        context.physicalDevice = std::move(device);
        break;
    }
    if (!*context.physicalDevice) {
        if (!rejected.empty()) throwDevice("no usable Vulkan device: " + rejected);
        if (!options.deviceName.empty())
            throwDevice("no Vulkan device's name contains \"" + options.deviceName +
                        "\" (see `halfway devices`)");
        throwDevice("no Vulkan device found (Debian: mesa-vulkan-drivers provides lavapipe)");
    }
    context.properties = context.physicalDevice.getProperties();
    context.queueFamily = *graphicsComputeFamily(context.physicalDevice);

    const float priority = 1.0f;
    ::vk::DeviceQueueCreateInfo queueInfo{
        .queueFamilyIndex = context.queueFamily, .queueCount = 1, .pQueuePriorities = &priority};
    ::vk::PhysicalDeviceVulkan13Features features13{
        .synchronization2 = true, .dynamicRendering = true, .maintenance4 = true};
    ::vk::PhysicalDeviceFeatures2 features{.pNext = &features13};
    std::vector<const char*> extensions;
    if (options.swapchain) extensions.push_back(VK_KHR_SWAPCHAIN_EXTENSION_NAME);
    if (options.hostMemoryImport)
        for (const auto& offered : context.physicalDevice.enumerateDeviceExtensionProperties())
            if (std::strcmp(offered.extensionName, VK_EXT_EXTERNAL_MEMORY_HOST_EXTENSION_NAME) ==
                0) {
                extensions.push_back(VK_EXT_EXTERNAL_MEMORY_HOST_EXTENSION_NAME);
                context.hostMemoryImport = true;
            }
    context.device = context.physicalDevice.createDevice(
        {.pNext = &features,
         .queueCreateInfoCount = 1,
         .pQueueCreateInfos = &queueInfo,
         .enabledExtensionCount = static_cast<std::uint32_t>(extensions.size()),
         .ppEnabledExtensionNames = extensions.data()});
    context.queue = context.device.getQueue(context.queueFamily, 0);
    context.commandPool = context.device.createCommandPool(
        {.flags = ::vk::CommandPoolCreateFlagBits::eResetCommandBuffer,
         .queueFamilyIndex = context.queueFamily});
    context.pipelineCache = context.device.createPipelineCache({});
    return context;
}

DeviceInfo describeDevice(const ::vk::raii::PhysicalDevice& device) {
    auto properties = device.getProperties();
    DeviceInfo info{.name = properties.deviceName.data(),
                    .type = ::vk::to_string(properties.deviceType),
                    .apiVersion = properties.apiVersion};
    if (properties.apiVersion >= VK_API_VERSION_1_2) {
        auto chain = device.getProperties2<::vk::PhysicalDeviceProperties2,
                                           ::vk::PhysicalDeviceVulkan12Properties>();
        const auto& p12 = chain.get<::vk::PhysicalDeviceVulkan12Properties>();
        info.driver = std::string(p12.driverName.data()) + " " + p12.driverInfo.data();
    }
    info.missing = missingCapability(device);
    info.usable = info.missing.empty();
    return info;
}

std::vector<DeviceInfo> listDevices() {
    ::vk::raii::Context loader;
    auto instance = makeInstance(loader, {});
    std::vector<DeviceInfo> result;
    for (auto& device : ::vk::raii::PhysicalDevices(instance))
        result.push_back(describeDevice(device));
    return result;
}

std::uint32_t findMemoryType(const Context& context, std::uint32_t typeBits,
                             ::vk::MemoryPropertyFlags flags) {
    auto memory = context.physicalDevice.getMemoryProperties();
    for (std::uint32_t i = 0; i < memory.memoryTypeCount; ++i)
        if ((typeBits & (1u << i)) && (memory.memoryTypes[i].propertyFlags & flags) == flags)
            return i;
    throwIo("no Vulkan memory type with " + ::vk::to_string(flags));
}

} // namespace halfway::vk
