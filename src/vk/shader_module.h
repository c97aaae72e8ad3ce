// Where halfway finds its own SPIR-V modules, and turning words into a shader module.
#pragma once

#include <filesystem>
#include <string_view>

#include "shader/spirv.h"
#include "vk/context.h"

namespace halfway::vk {

// The folder of halfway's compiled modules: $HALFWAY_SPIRV_DIR, else the build tree's.
std::filesystem::path spirvDirectory();

// halfway's module NAME (e.g. "forward.frag") from spirvDirectory().
shader::Words loadModule(std::string_view name);

::vk::raii::ShaderModule createShaderModule(const Context& context, const shader::Words& words);

} // namespace halfway::vk
