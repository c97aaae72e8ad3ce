// SPIR-V modules as data: reading a file, specializing constants and optimizing through
// SPIRV-Tools' optimizer, validating for Vulkan.
#pragma once

#include <cstdint>
#include <filesystem>
#include <span>
#include <string>
#include <vector>

namespace halfway::shader {

using Words = std::vector<std::uint32_t>;

// Reads a SPIR-V binary; throws halfway::Error(BadInput) naming the file when it is missing,
// empty, not a whole number of words or lacks the SPIR-V magic number.
Words readSpirv(const std::filesystem::path& file);

// One specialization constant's value as its 32-bit pattern (bools: 0 or 1).
struct SpecValue {
    std::uint32_t id;
    std::uint32_t bits;
};

// The module with the constants set and frozen, then folded and dead code removed: what is
// left is exactly what this variant runs, so no descriptor a variant does not touch remains
// statically used. Throws Error(Internal) naming `name` if the optimizer fails.
Words specialize(const Words& module, std::span<const SpecValue> values, const std::string& name);

// `spirv-opt -O`: SPIRV-Tools' performance passes, constants left specializable. Throws
// Error(Internal) naming `name` if the optimizer fails.
Words optimize(const Words& module, const std::string& name);

// spirv-val for the Vulkan 1.3 environment with default rules: empty when valid, else the
// validator's message.
std::string validate(const Words& module);

} // namespace halfway::shader
