// The version text: the build's own figures (build_info.h, written by CMake) and the headers'.
#include "app/version.h"

#include <sstream>

#include <spirv-tools/libspirv.h>
#include <vulkan/vulkan_core.h>

#include "build_info.h"

namespace halfway::app {

std::string versionText() {
    constexpr std::uint32_t vk = VK_HEADER_VERSION_COMPLETE;
    std::ostringstream text;
    text << "halfway " << HALFWAY_VERSION << " (commit " << HALFWAY_GIT_COMMIT << ")\n"
         << "Vulkan headers " << VK_API_VERSION_MAJOR(vk) << "." << VK_API_VERSION_MINOR(vk) << "."
         << VK_API_VERSION_PATCH(vk) << "\n"
         << spvSoftwareVersionDetailsString() << "\n"
         << "glslang " << HALFWAY_GLSLANG_VERSION << " (the glslangValidator of the shaders)";
    return text.str();
}

} // namespace halfway::app
