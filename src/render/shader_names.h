// The names a learner's shader is fed by: every vertex attribute, varying, uniform and
// specialization constant halfway knows, its GLSL type and what halfway puts there from which
// setting. `halfway shader-names`, docs/your-shader.md, the interface check and the values a
// frame writes all read this one table.
#pragma once

#include <cstdint>
#include <set>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "shader/named_interface.h"

namespace halfway::render {

// What a name is fed as.
enum class NameKind {
    Attribute, // a vertex shader input
    Varying,   // a vertex shader output and fragment shader input
    Uniform,   // a member of any uniform block (LearnOpenGL's loose uniforms included)
    Sampler,   // a sampler2D named for one of the material's maps (any other is its texture)
};

// Each uniform's value, as FileShading writes it (file_shading.cpp).
enum class UniformId {
    ViewPos,
    LightPos,
    LightColor,
    LightPositions,
    LightColors,
    LightCount,
    Shininess,
    Blinn,
    SpecularModel,
    Gamma,
    Transfer,
    GammaValue,
    Attenuation,
    MinLightDistance,
    TextureMode,
    Albedo,
    Ambient,
    SpecularColor,
    SpecularFromAlbedo,
    NormalStrength,
    Model,
    View,
    Projection,
};

struct ShaderName {
    std::string_view name;
    NameKind kind;
    shader::NamedType type; // arraySize 1 for an array of any length up to HW_MAX_LIGHTS
    std::string_view what;  // what halfway puts there, and from which setting
    int id = 0; // a UniformId, a varying's or attribute's location, or a sampler's binding
    bool constant = false; // may also be a specialization constant (layout(constant_id = ...))
};

// Every name, attributes first, then varyings, then uniforms, then samplers.
std::span<const ShaderName> shaderNames();

// The row of `name` of `kind`, or null.
const ShaderName* findName(std::string_view name, NameKind kind);

// Whether `actual` is what the row takes: its type exactly, or for an array row an array of
// 1 to HW_MAX_LIGHTS elements.
bool fits(const ShaderName& row, const shader::NamedType& actual);

// The binding (HW_SET_TEXTURE's) of a sampler2D named `name`: a map's by its row, the object's
// texture (HW_BINDING_TEXTURE) for any other name.
std::uint32_t samplerBinding(std::string_view name);

// The row's type as a learner declares it: "vec3", "vec3[N]", "bool", "sampler2D".
std::string declaredType(const ShaderName& row);

// The names of one kind, comma-separated, for messages: "aPos, aNormal, aTexCoords, ...".
std::string knownNames(NameKind kind, bool constantsOnly = false);

// The whole table as text, one name a line under a heading per kind (halfway shader-names).
std::string namesTable();

// The output halfway appends to a learner's fragment stage: a float32 copy of theirs at
// location 1 (render/file_shading.cpp).
inline constexpr const char* kLinearOutputName = "hw_linear_output";

// The line of `source` where `name` is first declared (a line naming it beside `uniform`, `in`,
// `out`, `const` or `buffer`), else the first line naming it; 0 when none does.
int declarationLine(const std::string& source, const std::string& name);

// Every problem of one stage against the table, each "FILE:LINE: text". `ownVaryings`: the
// learner gave both stages, so a varying halfway does not know is theirs to name, as long as
// the other stage has it too (`otherStageVaryings`).
std::vector<std::string> checkStage(const shader::NamedInterface& names, const std::string& file,
                                    const std::string& source, bool ownVaryings,
                                    const std::set<std::string>& otherStageVaryings);

// The names check alone (halfway validate FILE.frag): `module` reflected, checked as one stage
// given alone; `source` is the file's text, for the declarations' lines.
std::vector<std::string> checkNames(const shader::Words& module, const std::string& file,
                                    const std::string& source);

} // namespace halfway::render
