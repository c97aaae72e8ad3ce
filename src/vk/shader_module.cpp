// Locating halfway's SPIR-V and creating shader modules.
#include "vk/shader_module.h"

#include <cstdlib>

#include "base/error.h"
#include "shader/builtin.h"

namespace halfway::vk {

std::optional<std::filesystem::path> spirvOverride() {
    if (const char* dir = std::getenv("HALFWAY_SPIRV_DIR"); dir && *dir) return dir;
    return std::nullopt;
}

std::vector<std::string> moduleNames() {
    std::vector<std::string> names;
    for (const auto& module : shader::builtinModules())
        names.emplace_back(module.name);
    return names;
}

shader::Words loadModule(std::string_view name) {
    if (auto dir = spirvOverride()) return shader::readSpirv(*dir / (std::string(name) + ".spv"));
    for (const auto& module : shader::builtinModules())
        if (module.name == name) return {module.words.begin(), module.words.end()};
    throwIo("halfway has no built-in SPIR-V module " + std::string(name));
}

::vk::raii::ShaderModule createShaderModule(const Context& context, const shader::Words& words) {
    return context.device.createShaderModule(
        {.codeSize = words.size() * sizeof(std::uint32_t), .pCode = words.data()});
}

} // namespace halfway::vk
