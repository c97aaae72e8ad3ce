// Where halfway finds its own SPIR-V modules, and turning words into a shader module.
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "shader/spirv.h"
#include "vk/context.h"

namespace halfway::vk {

// $HALFWAY_SPIRV_DIR when set: a folder of NAME.spv files used instead of the built-in modules.
std::optional<std::filesystem::path> spirvOverride();

// The names of halfway's modules (e.g. "forward.frag"): the built-in ones, in the order of the
// shader list.
std::vector<std::string> moduleNames();

// halfway's module NAME: from spirvOverride() when set, else built into the binary.
shader::Words loadModule(std::string_view name);

::vk::raii::ShaderModule createShaderModule(const Context& context, const shader::Words& words);

} // namespace halfway::vk
