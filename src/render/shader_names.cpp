// The names table of a learner's shader.
#include "render/shader_names.h"

#include <algorithm>
#include <array>
#include <map>
#include <regex>
#include <set>
#include <sstream>

#include "base/text.h"
#include "shading.h"

namespace halfway::render {
namespace {

using shader::NamedType;
using shader::Scalar;

constexpr NamedType kFloat{Scalar::Float, 1};
constexpr NamedType kInt{Scalar::Int, 1};
constexpr NamedType kBool{Scalar::Bool, 1};
constexpr NamedType kVec2{Scalar::Float, 2};
constexpr NamedType kVec3{Scalar::Float, 3};
constexpr NamedType kVec3Array{Scalar::Float, 3, 1, 1};
constexpr NamedType kMat3{Scalar::Float, 3, 3};
constexpr NamedType kMat4{Scalar::Float, 4, 4};
constexpr NamedType kSampler{}; // a sampler2D: reflection's NamedResource::sampler2D says so

constexpr int id(UniformId u) {
    return int(u);
}

// Locations are halfway's, whatever the compiler chose: both stages are relocated by name.
const std::array kNames = {
    ShaderName{"aPos", NameKind::Attribute, kVec3, "the point's world position", 0},
    ShaderName{"aNormal", NameKind::Attribute, kVec3, "the quad's unit normal", 1},
    ShaderName{"aTexCoords", NameKind::Attribute, kVec2,
               "the texture coordinate: the quad's uv times uv_repeat", 2},
    ShaderName{"aTangent", NameKind::Attribute, kVec3, "the quad's unit tangent", 3},
    ShaderName{"aBitangent", NameKind::Attribute, kVec3, "normal × tangent", 4},
    ShaderName{"FragPos", NameKind::Varying, kVec3, "world position (halfway's vertex stage)", 0},
    ShaderName{"Normal", NameKind::Varying, kVec3, "world normal (halfway's vertex stage)", 1},
    ShaderName{"TexCoords", NameKind::Varying, kVec2, "texture coordinate (halfway's vertex stage)",
               2},
    ShaderName{"Tangent", NameKind::Varying, kVec3, "world tangent (halfway's vertex stage)", 3},
    ShaderName{"Bitangent", NameKind::Varying, kVec3, "normal × tangent (halfway's vertex stage)",
               4},
    ShaderName{"TBN", NameKind::Varying, kMat3,
               "mat3(Tangent, Bitangent, Normal): tangent space → world (halfway's vertex stage)",
               5},
    ShaderName{"viewPos", NameKind::Uniform, kVec3, "the camera's world position (camera.position)",
               id(UniformId::ViewPos)},
    ShaderName{"lightPos", NameKind::Uniform, kVec3, "light 0's position (lights[0].position)",
               id(UniformId::LightPos)},
    ShaderName{"lightColor", NameKind::Uniform, kVec3,
               "light 0's colour, zero without lights (lights[0].color)",
               id(UniformId::LightColor)},
    ShaderName{"lightPositions", NameKind::Uniform, kVec3Array,
               "each light's position, N as declared (lights[i].position)",
               id(UniformId::LightPositions)},
    ShaderName{"lightColors", NameKind::Uniform, kVec3Array,
               "each light's colour; lights past the scene's are zero (lights[i].color)",
               id(UniformId::LightColors)},
    ShaderName{"lightCount", NameKind::Uniform, kInt, "the scene's number of lights",
               id(UniformId::LightCount), true},
    ShaderName{"shininess", NameKind::Uniform, kFloat,
               "the object's specular exponent (specular.shininess, --shininess)",
               id(UniformId::Shininess)},
    ShaderName{"blinn", NameKind::Uniform, kBool,
               "true when the object's model is blinn-phong (specular.model, --specular)",
               id(UniformId::Blinn), true},
    ShaderName{"specularModel", NameKind::Uniform, kInt,
               "the object's model as shading.h's kSpecularPhong or kSpecularBlinnPhong",
               id(UniformId::SpecularModel), true},
    ShaderName{"gamma", NameKind::Uniform, kBool,
               "true when the shader is to encode: --gamma shader or twice", id(UniformId::Gamma),
               true},
    ShaderName{"transfer", NameKind::Uniform, kInt,
               "the curve the shader encodes with, shading.h's kTransfer* (--transfer)",
               id(UniformId::Transfer), true},
    ShaderName{"gammaValue", NameKind::Uniform, kFloat,
               "the power curve's exponent G (--gamma-value)", id(UniformId::GammaValue), true},
    ShaderName{"attenuation", NameKind::Uniform, kInt,
               "shading.h's kAttenuation* of the scene's attenuation (--attenuation)",
               id(UniformId::Attenuation), true},
    ShaderName{"minLightDistance", NameKind::Uniform, kFloat, "min_light_distance",
               id(UniformId::MinLightDistance)},
    ShaderName{"textureMode", NameKind::Uniform, kInt,
               "how the sampler's value becomes linear, shading.h's kTexture* (--texture-decode)",
               id(UniformId::TextureMode), true},
    ShaderName{"albedo", NameKind::Uniform, kVec3, "the material's albedo (material.albedo)",
               id(UniformId::Albedo)},
    ShaderName{"ambient", NameKind::Uniform, kFloat, "the material's ambient (material.ambient)",
               id(UniformId::Ambient)},
    ShaderName{"specularColor", NameKind::Uniform, kVec3,
               "the material's specular colour (specular.color; the albedo's when \"albedo\")",
               id(UniformId::SpecularColor)},
    ShaderName{"specularFromAlbedo", NameKind::Uniform, kBool,
               "true when specular.color is \"albedo\": the texture tints the highlight",
               id(UniformId::SpecularFromAlbedo)},
    ShaderName{"normalStrength", NameKind::Uniform, kFloat,
               "what the normal map's x and y are scaled by (material.normal_strength)",
               id(UniformId::NormalStrength)},
    ShaderName{"model", NameKind::Uniform, kMat4, "the identity: aPos is already in world space",
               id(UniformId::Model)},
    ShaderName{"view", NameKind::Uniform, kMat4, "world → view: glm::lookAt of the camera",
               id(UniformId::View)},
    ShaderName{"projection", NameKind::Uniform, kMat4,
               "view → Vulkan clip space (y down, reversed depth 0..1) for the image's aspect",
               id(UniformId::Projection)},
    ShaderName{"normalMap", NameKind::Sampler, kSampler,
               "the material's normal map (material.normal_map), read as --map-decode says; "
               "without one (or --maps off) it reads (0.5, 0.5, 1), the surface's own normal",
               HW_BINDING_NORMAL_MAP},
    ShaderName{"texture_normal1", NameKind::Sampler, kSampler, "the same as normalMap",
               HW_BINDING_NORMAL_MAP},
    ShaderName{"specularMap", NameKind::Sampler, kSampler,
               "the material's specular map (material.specular_map), read as --map-decode says; "
               "white without one (or --maps off)",
               HW_BINDING_SPECULAR_MAP},
    ShaderName{"texture_specular1", NameKind::Sampler, kSampler, "the same as specularMap",
               HW_BINDING_SPECULAR_MAP},
};

} // namespace

std::span<const ShaderName> shaderNames() {
    return kNames;
}

const ShaderName* findName(std::string_view name, NameKind kind) {
    for (const ShaderName& row : kNames)
        if (row.name == name && row.kind == kind) return &row;
    return nullptr;
}

bool fits(const ShaderName& row, const shader::NamedType& actual) {
    // A bool in a uniform block is a 32-bit uint in SPIR-V.
    if (row.type.scalar == Scalar::Bool && actual.scalar == Scalar::UInt) {
        shader::NamedType asBool = actual;
        asBool.scalar = Scalar::Bool;
        return fits(row, asBool);
    }
    if (row.type.arraySize == 0) return actual == row.type;
    return !actual.nestedArray && actual.scalar == row.type.scalar &&
           actual.vecsize == row.type.vecsize && actual.columns == row.type.columns &&
           actual.arraySize >= 1 && actual.arraySize <= HW_MAX_LIGHTS;
}

std::uint32_t samplerBinding(std::string_view name) {
    const ShaderName* row = findName(name, NameKind::Sampler);
    return row ? std::uint32_t(row->id) : HW_BINDING_TEXTURE;
}

std::string declaredType(const ShaderName& row) {
    if (row.kind == NameKind::Sampler) return "sampler2D";
    shader::NamedType element = row.type;
    element.arraySize = 0;
    return shader::toString(element) + (row.type.arraySize ? "[N]" : "");
}

std::string knownNames(NameKind kind, bool constantsOnly) {
    std::string text;
    for (const ShaderName& row : kNames)
        if (row.kind == kind && (!constantsOnly || row.constant))
            text += (text.empty() ? "" : ", ") + std::string(row.name);
    return text;
}

std::string namesTable() {
    std::string text;
    auto section = [&](const char* heading, NameKind kind) {
        text += std::string(heading) + "\n";
        for (const ShaderName& row : kNames) {
            if (row.kind != kind) continue;
            std::string line = "  " + declaredType(row) + " " + std::string(row.name);
            line.resize(std::max<std::size_t>(line.size() + 1, 28), ' ');
            text +=
                line + std::string(row.what) + (row.constant ? " [also a constant]" : "") + "\n";
        }
    };
    section("vertex attributes (a vertex shader's inputs, any location):", NameKind::Attribute);
    section("varyings (fragment inputs, loose or in any block, any order):", NameKind::Varying);
    section("uniforms (loose, or members of any uniform block):", NameKind::Uniform);
    section("samplers (sampler2D, at most one for each of the material's textures):",
            NameKind::Sampler);
    text += "  sampler2D (any other name)  the object's texture, stored as --texture-decode "
            "says; an untextured object samples white\n";
    text += "output\n  vec4 at location 0 (any name)   the display attachment's value (--gamma)\n";
    text +=
        "constants (layout(constant_id = any) const ...): " + knownNames(NameKind::Uniform, true) +
        ", by name, as the uniforms above\n";
    return text;
}

int declarationLine(const std::string& source, const std::string& name) {
    const std::regex word("\\b" + name + "\\b");
    const std::regex declaration("\\b(uniform|in|out|const|buffer)\\b");
    std::istringstream in(source);
    std::string line;
    int first = 0;
    bool inComment = false;
    for (int number = 1; std::getline(in, line); ++number) {
        // Comments name things too; only the code of the line counts.
        std::string code;
        for (std::size_t i = 0; i < line.size(); ++i) {
            if (inComment) {
                if (line.compare(i, 2, "*/") == 0) inComment = false, ++i;
            } else if (line.compare(i, 2, "/*") == 0) {
                inComment = true, ++i;
            } else if (line.compare(i, 2, "//") == 0) {
                break;
            } else {
                code += line[i];
            }
        }
        if (!std::regex_search(code, word)) continue;
        if (!first) first = number;
        if (std::regex_search(code, declaration)) return number;
    }
    return first;
}

namespace {

// Problems of one module, each "FILE:LINE: text".
class NameCheck {
  public:
    NameCheck(std::string file, const std::string& source)
        : file_(std::move(file)), source_(source) {}

    void problem(const std::string& name, const std::string& text) {
        const int line = name.empty() ? 0 : declarationLine(source_, name);
        problems_.push_back(file_ + (line ? ":" + std::to_string(line) : "") + ": " + text);
    }
    std::vector<std::string>& problems() { return problems_; }

  private:
    std::string file_;
    const std::string& source_;
    std::vector<std::string> problems_;
};

void checkRow(NameCheck& check, const std::string& name, const NamedType& type, NameKind kind,
              const char* what) {
    const ShaderName* row = findName(name, kind);
    if (!row) {
        check.problem(name, std::string(what) + " `" + name + "` is not a name halfway feeds; " +
                                "it knows " + knownNames(kind));
    } else if (!fits(*row, type)) {
        check.problem(name, std::string(what) + " `" + name + "` is " + shader::toString(type) +
                                ", halfway feeds it as " + declaredType(*row) +
                                (row->type.arraySize
                                     ? " (N from 1 to " + std::to_string(HW_MAX_LIGHTS) + ")"
                                     : ""));
    }
}

} // namespace

std::vector<std::string> checkStage(const shader::NamedInterface& names, const std::string& file,
                                    const std::string& source, bool ownVaryings,
                                    const std::set<std::string>& otherStageVaryings) {
    NameCheck c(file, source);
    if (names.stage != shader::Stage::Vertex && names.stage != shader::Stage::Fragment)
        c.problem("", "a " + shader::toString(names.stage) +
                          " shader; halfway feeds vertex and fragment shaders");
    for (const shader::NamedBlock& block : names.uniformBlocks)
        for (const shader::NamedMember& m : block.members)
            checkRow(c, m.name, m.type, NameKind::Uniform, "uniform");
    // One sampler for each of the material's textures: the named maps, and any other name for
    // the object's texture.
    std::map<std::uint32_t, std::string> samplers;
    for (const shader::NamedResource& r : names.resources) {
        if (r.sampler2D) {
            const std::uint32_t binding = samplerBinding(r.name);
            const auto [first, added] = samplers.emplace(binding, r.name);
            if (!added)
                c.problem(r.name, "a second sampler `" + r.name + "` for " +
                                      (binding == HW_BINDING_TEXTURE
                                           ? "the object's texture (`" + first->second +
                                                 "` is the first): the maps are " +
                                                 knownNames(NameKind::Sampler) +
                                                 "; any other name"
                                                 " is the texture"
                                           : "the map `" + first->second + "` reads"));
        } else {
            c.problem(r.name, "`" + r.name + "` is a " + shader::toString(r.type) +
                                  "; halfway feeds uniforms and sampler2Ds only");
        }
    }
    if (names.pushConstantSize)
        c.problem("push_constant", "a push-constant block; halfway feeds uniforms by name");
    for (const shader::NamedConstant& k : names.constants) {
        const ShaderName* row = findName(k.name, NameKind::Uniform);
        if (!row || !row->constant) {
            c.problem(k.name, "constant `" + k.name + "` is not a name halfway sets; it sets " +
                                  knownNames(NameKind::Uniform, true));
        } else if (k.type != row->type.scalar) {
            c.problem(k.name, "constant `" + k.name + "` is " + shader::typeName(k.type, 1) +
                                  ", halfway sets it as " + declaredType(*row));
        }
    }
    const bool vertex = names.stage == shader::Stage::Vertex;
    for (const shader::NamedVarying& v : vertex ? names.inputs : names.outputs) {
        if (vertex) {
            checkRow(c, v.name, v.type, NameKind::Attribute, "vertex input");
        } else if (v.name != kLinearOutputName &&
                   (v.location != 0 || v.type != NamedType{Scalar::Float, 4} || v.inBlock)) {
            c.problem(v.name, "output `" + v.name + "` is " + shader::toString(v.type) +
                                  " at location " + std::to_string(v.location) +
                                  "; halfway takes one vec4 at location 0");
        }
    }
    const auto& varyings = vertex ? names.outputs : names.inputs;
    for (const shader::NamedVarying& v : varyings) {
        if (ownVaryings && !findName(v.name, NameKind::Varying)) {
            if (!otherStageVaryings.count(v.name))
                c.problem(v.name, std::string(vertex ? "output" : "input") + " `" + v.name +
                                      "` is not " + (vertex ? "read" : "written") +
                                      " by the other stage, nor a name halfway feeds (" +
                                      knownNames(NameKind::Varying) + ")");
            continue;
        }
        checkRow(c, v.name, v.type, NameKind::Varying, vertex ? "output" : "input");
    }
    return std::move(c.problems());
}

std::vector<std::string> checkNames(const shader::Words& module, const std::string& file,
                                    const std::string& source) {
    return checkStage(shader::reflectNamed(module, file), file, source, false, {});
}

} // namespace halfway::render
