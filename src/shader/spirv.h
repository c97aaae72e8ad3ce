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

// Writes a SPIR-V binary; throws halfway::Error(Internal) naming the file and the system's
// reason when it cannot be opened, written or closed (a full disk shows only at the close).
void writeSpirv(const std::filesystem::path& file, const Words& words);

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

// The linked SPIRV-Tools' version, e.g. "v2023.1".
std::string toolsVersion();

// A module as far as the linked SPIRV-Tools knows it: `words` without the instructions its
// parser refuses for an opcode or an operand value it does not know (a capability, a
// decoration, ... newer than it), and `unknown` naming what it did not know: "capability 4473",
// "opcode 5999", "decoration 9999", "extension SPV_X_y" (an OpExtension it does not recognize
// is kept: it parses, but its rules are not checked). `unknown` is empty when SPIRV-Tools knows
// everything, or when the words do not split into instructions (validate() says why).
struct KnownPart {
    Words words;
    std::vector<std::string> unknown;
    bool stripped = false; // some instructions were removed: only `words` parses
};
KnownPart knownPart(const Words& module);

} // namespace halfway::shader
