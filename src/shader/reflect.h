// A module's pipeline interface read from its SPIR-V (entry points, descriptors, push constants,
// specialization constants, located inputs and outputs), as plain data that can be compared.
#pragma once

#include <compare>
#include <cstdint>
#include <string>
#include <vector>

#include "shader/spirv.h"

namespace halfway::shader {

enum class Stage {
    Vertex,
    Fragment,
    Compute,
    TessellationControl,
    TessellationEvaluation,
    Geometry,
    Task,
    Mesh,
    RayTracing, // ray generation, intersection, any-hit, closest-hit, miss, callable
    Other,
};

enum class DescriptorType {
    UniformBuffer,
    StorageBuffer,
    CombinedImageSampler,
    SampledImage,
    StorageImage,
    Sampler,
    UniformTexelBuffer,
    StorageTexelBuffer,
    Other,
};

// The scalar kinds a specialization constant or a located variable's component can have.
enum class Scalar { Bool, Int, UInt, Float, Other };

struct EntryPoint {
    std::string name;
    Stage stage = Stage::Other;
    auto operator<=>(const EntryPoint&) const = default;
};

struct Binding {
    std::uint32_t set = 0;
    std::uint32_t binding = 0;
    DescriptorType type = DescriptorType::Other;
    auto operator<=>(const Binding&) const = default;
};

struct SpecConstant {
    std::uint32_t id = 0;
    Scalar type = Scalar::Other;
    std::uint32_t defaultBits = 0; // the 32-bit pattern; bools 0 or 1
    auto operator<=>(const SpecConstant&) const = default;
};

// A Location-decorated Input or Output variable: its scalar kind and component count
// (vec3: Float × 3); built-ins are not listed.
struct Located {
    std::uint32_t location = 0;
    Scalar type = Scalar::Other;
    std::uint32_t components = 1;
    auto operator<=>(const Located&) const = default;
};

// Every list is sorted (bindings by set then binding, the rest by id or location), so two
// interfaces compare equal exactly when they declare the same things.
struct Interface {
    std::vector<EntryPoint> entryPoints;
    std::vector<Binding> bindings;
    std::uint32_t pushConstantSize = 0; // bytes of the push-constant block, 0 without one
    std::vector<SpecConstant> specConstants;
    std::vector<Located> inputs, outputs;
};

// Reads the interface with SPIRV-Cross's reflection; each list holds what any entry point uses (a
// module without entry points declares only its specialization constants). Throws
// Error(BadInput) naming `name` when the words do not parse as SPIR-V, are not valid for Vulkan
// 1.3 (validate() says why) or SPIRV-Cross cannot reflect them.
Interface reflect(const Words& module, const std::string& name);

// Short names for messages: "fragment", "combined image sampler", "vec3", "int".
std::string toString(Stage stage);
std::string toString(DescriptorType type);
std::string typeName(Scalar type, std::uint32_t components);

} // namespace halfway::shader
