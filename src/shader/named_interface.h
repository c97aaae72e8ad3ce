// A learner's module as halfway feeds it: its uniforms, samplers, varyings and specialization
// constants by name, with the offsets and types SPIRV-Cross reads from it; and the module with
// its descriptor sets, bindings and locations rewritten to the ones halfway chose by name.
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "shader/reflect.h"
#include "shader/spirv.h"

namespace halfway::shader {

// A GLSL type as far as halfway feeds it: a scalar, vector or matrix, possibly an array.
struct NamedType {
    Scalar scalar = Scalar::Other; // Other: a struct, an image, anything else
    std::uint32_t vecsize = 1;     // components of a vector or of a matrix column
    std::uint32_t columns = 1;     // a matrix's columns; 1 otherwise
    std::uint32_t arraySize = 0;   // 0: not an array
    bool nestedArray = false;      // an array of arrays
    bool operator==(const NamedType&) const = default;
};

// "vec3", "mat4", "float[4]", "bool".
std::string toString(const NamedType& type);

// A member of a uniform block, where its bytes lie.
struct NamedMember {
    std::string name;
    NamedType type;
    std::uint32_t offset = 0;
    std::uint32_t arrayStride = 0;  // bytes between array elements
    std::uint32_t matrixStride = 0; // bytes between a matrix's columns
};

// A uniform block: LearnOpenGL's loose uniforms all sit in one, `gl_DefaultUniformBlock`.
struct NamedBlock {
    std::uint32_t variable = 0; // the variable's id
    std::string typeName;       // the block's name: "gl_DefaultUniformBlock", "Frame"
    std::uint32_t size = 0;     // declared size in bytes
    std::vector<NamedMember> members;
};

// Any other descriptor: a sampler, or something halfway does not feed.
struct NamedResource {
    std::uint32_t variable = 0;
    std::string name;
    DescriptorType type = DescriptorType::Other;
    bool sampler2D = false; // a combined image sampler of a 2D, non-arrayed, non-shadow image
};

// A stage input or output: loose, or a member of an interface block.
struct NamedVarying {
    std::string name;
    NamedType type;
    std::uint32_t location = 0; // where the compiler put it
    std::uint32_t variable = 0; // the variable's id (the block's, for a member)
    bool inBlock = false;
    std::uint32_t blockType = 0; // the block's struct type id
    std::uint32_t member = 0;    // the member's index in the block
};

struct NamedConstant {
    std::string name;
    std::uint32_t constantId = 0;
    Scalar type = Scalar::Other;
    std::uint32_t defaultBits = 0;
};

struct NamedInterface {
    Stage stage = Stage::Other;
    std::vector<NamedBlock> uniformBlocks;
    std::vector<NamedResource> resources; // every descriptor that is not a uniform block
    std::uint32_t pushConstantSize = 0;
    std::vector<NamedVarying> inputs, outputs; // built-ins left out
    std::vector<NamedConstant> constants;
};

// Reads the names of `module` (a valid module with one entry point, as compileGlsl returns).
// Throws Error(BadInput) naming `name` if SPIRV-Cross cannot reflect it.
NamedInterface reflectNamed(const Words& module, const std::string& name);

// Where halfway puts a descriptor and a varying: by variable id, and by (block type, member).
struct Relocation {
    std::map<std::uint32_t, std::pair<std::uint32_t, std::uint32_t>> descriptors; // set, binding
    std::map<std::uint32_t, std::uint32_t> variableLocations;
    std::map<std::pair<std::uint32_t, std::uint32_t>, std::uint32_t> memberLocations;
};

// The module with the DescriptorSet, Binding and Location decorations the relocation names
// rewritten. A block variable whose members are given locations loses its own Location, and its
// members are decorated one by one, so two stages that declared their varyings in different
// orders still match by name.
Words relocate(const Words& module, const Relocation& relocation);

} // namespace halfway::shader
