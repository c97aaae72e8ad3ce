// Locating halfway's SPIR-V and creating shader modules.
#include "vk/shader_module.h"

#include <cstdlib>
#include <string>

namespace halfway::vk {

std::filesystem::path spirvDirectory() {
    if (const char* dir = std::getenv("HALFWAY_SPIRV_DIR"); dir && *dir) return dir;
    return HALFWAY_SPIRV_DIR;
}

shader::Words loadModule(std::string_view name) {
    return shader::readSpirv(spirvDirectory() / (std::string(name) + ".spv"));
}

::vk::raii::ShaderModule createShaderModule(const Context& context, const shader::Words& words) {
    return context.device.createShaderModule(
        {.codeSize = words.size() * sizeof(std::uint32_t), .pCode = words.data()});
}

} // namespace halfway::vk
