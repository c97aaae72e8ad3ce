// halfway's own SPIR-V modules, built into the binary: a C++ source generated at build time from
// the build's .spv files (cmake/EmbedSpirv.cmake), one entry per shader of shaders/CMakeLists.txt.
#pragma once

#include <cstdint>
#include <span>
#include <string_view>

namespace halfway::shader {

struct BuiltinModule {
    std::string_view name; // the shader's file name, e.g. "forward.frag"
    std::span<const std::uint32_t> words;
};

// Every built-in module, in the order of the shader list. Defined in the generated source of the
// halfway_builtin_spirv library.
std::span<const BuiltinModule> builtinModules();

} // namespace halfway::shader
