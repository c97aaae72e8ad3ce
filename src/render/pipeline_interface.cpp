// halfway's module slots, the layouts built from them, and the comparison with a module.
#include "render/pipeline_interface.h"

#include <algorithm>
#include <cstring>
#include <type_traits>

#include "scene/settings.h"
#include "shading.h"

namespace halfway::render {
namespace {

using shader::Binding;
using shader::DescriptorType;
using shader::Located;
using shader::Scalar;
using shader::SpecConstant;
using shader::Stage;

// What forward.vert writes and forward.frag reads, in one place so the two cannot disagree.
std::vector<Located> forwardVaryings() {
    std::vector<Located> varyings = {
        {0, Scalar::Float, 4}, // xy: P in the quad's frame, zw: uv
        {1, Scalar::Float, 4}, // albedo, ambient (flat)
        {2, Scalar::Float, 4}, // specular colour, shininess (flat)
        {3, Scalar::Float, 4}, // camera in the quad's frame, normal map strength (flat)
    };
    for (std::uint32_t i = 0; i < HW_VARYING_LIGHT_VECS; ++i) // packed light data (flat)
        varyings.push_back({4 + i, Scalar::Float, 4});
    return varyings;
}
const std::vector<Located> kForwardVaryings = forwardVaryings();

std::uint32_t floatBits(float value) {
    std::uint32_t bits = 0;
    std::memcpy(&bits, &value, sizeof(bits));
    return bits;
}

template <typename T> constexpr Scalar scalarOf() {
    if constexpr (std::is_same_v<T, bool>) return Scalar::Bool;
    if constexpr (std::is_same_v<T, int>) return Scalar::Int;
    return Scalar::Float;
}
template <typename T> std::uint32_t bitsOf(double value) {
    if constexpr (std::is_same_v<T, float>) return floatBits(float(value));
    return std::uint32_t(std::int32_t(value));
}

// forward.frag's constants as declared (HW_FORWARD_CONSTANTS), with the GLSL defaults: what an
// unspecialized pipeline would run.
const std::vector<SpecConstant> kForwardConstants = {
#define HW_EXPECTED_CONSTANT(id, kind, name, value) {id, scalarOf<kind>(), bitsOf<kind>(value)},
    HW_FORWARD_CONSTANTS(HW_EXPECTED_CONSTANT)
#undef HW_EXPECTED_CONSTANT
};

// The values of a setting's shading constants, as validate sweeps them.
template <typename E> std::vector<std::uint32_t> settingValues() {
    std::vector<std::uint32_t> values;
    for (int c : scene::constants<E>())
        values.push_back(std::uint32_t(c));
    return values;
}

std::vector<std::uint32_t> range(std::uint32_t first, std::uint32_t last) {
    std::vector<std::uint32_t> values;
    for (std::uint32_t v = first; v <= last; ++v)
        values.push_back(v);
    return values;
}

std::vector<ModuleSlot> makeSlots() {
    const Binding frame{HW_SET_FRAME, HW_BINDING_FRAME, DescriptorType::UniformBuffer};
    const Binding objects{HW_SET_FRAME, HW_BINDING_OBJECTS, DescriptorType::StorageBuffer};
    const Binding texture{HW_SET_TEXTURE, HW_BINDING_TEXTURE, DescriptorType::CombinedImageSampler};
    const Binding normalMap{HW_SET_TEXTURE, HW_BINDING_NORMAL_MAP,
                            DescriptorType::CombinedImageSampler};
    const Binding specularMap{HW_SET_TEXTURE, HW_BINDING_SPECULAR_MAP,
                              DescriptorType::CombinedImageSampler};
    const Binding object{HW_SET_OBJECT, HW_BINDING_OBJECT, DescriptorType::UniformBuffer};
    const std::vector<std::uint32_t> kTransfers = settingValues<scene::Transfer>();
    std::vector<std::uint32_t> textureModes = {std::uint32_t(shading::kTextureNone)};
    for (std::uint32_t mode : settingValues<scene::TextureDecode>())
        textureModes.push_back(mode);
    std::vector<ModuleSlot> slots = {
        {.name = "forward.vert",
         .expected = {.entryPoints = {{"main", Stage::Vertex}},
                      .bindings = {frame, objects},
                      .specConstants = {{HW_SPEC_LIGHT_COUNT, Scalar::Int, 1}},
                      .outputs = kForwardVaryings},
         .choices = {{HW_SPEC_LIGHT_COUNT, "light count", range(0, HW_MAX_LIGHTS)}}},
        {.name = "forward.frag",
         .expected = {.entryPoints = {{"main", Stage::Fragment}},
                      .bindings = {frame, texture, normalMap, specularMap, object},
                      .specConstants = kForwardConstants,
                      .inputs = kForwardVaryings,
                      .outputs = {{0, Scalar::Float, 4}, {1, Scalar::Float, 4}}},
         // In the order of HW_FORWARD_CONSTANTS.
         .choices = {{0, "specular model", settingValues<scene::SpecularModel>()},
                     {1, "light count", range(0, HW_MAX_LIGHTS)},
                     {2, "attenuation", settingValues<scene::Attenuation>()},
                     {3, "encode", settingValues<scene::GammaMode>()},
                     {4, "transfer", kTransfers},
                     {5, "texture", textureModes},
                     {6, "write linear", {0, 1}},
                     // pow, and the squaring path (64: six squarings)
                     {7, "integer exponent", {0, 64}},
                     {8, "specular colour from albedo", {0, 1}},
                     {9, "min_light_distance²", {floatBits(1e-4f)}},
                     {10, "1/min_light_distance", {floatBits(100.0f)}},
                     {11, "gamma value", {floatBits(2.2f)}},
                     // Only the default is swept; the grey variants are drawn, under the
                     // validation layer, by every test render of a grey-lit scene (the
                     // lecture's scenes, and 64 grey lights among the hard cases).
                     {12, "grey lights", {0}},
                     {13, "view", settingValues<scene::View>()},
                     {14, "normal map", {0, 1}},
                     {15, "specular map", {0, 1}}}},
        {.name = "uber.vert",
         .expected = {.entryPoints = {{"main", Stage::Vertex}},
                      .bindings = {frame, objects},
                      .outputs = {{0, Scalar::Float, 3}, {1, Scalar::Float, 2}}}},
        {.name = "uber.frag",
         .expected = {.entryPoints = {{"main", Stage::Fragment}},
                      .bindings = {frame, texture},
                      .pushConstantSize = 64, // GpuUberObject
                      .specConstants = {{HW_SPEC_WRITE_LINEAR, Scalar::Bool, 0}},
                      .inputs = {{0, Scalar::Float, 3}, {1, Scalar::Float, 2}},
                      .outputs = {{0, Scalar::Float, 4}, {1, Scalar::Float, 4}}},
         .choices = {{HW_SPEC_WRITE_LINEAR, "write linear", {0, 1}}}},
        // halfway's vertex stage of a learner's fragment shader; its block's binding is given by
        // name when a program is made (render/file_shading.h).
        {.name = "learner.vert",
         .expected = {.entryPoints = {{"main", Stage::Vertex}},
                      .bindings = {{HW_SET_OBJECT, 0, DescriptorType::UniformBuffer}},
                      .inputs = {{0, Scalar::Float, 3},
                                 {1, Scalar::Float, 3},
                                 {2, Scalar::Float, 2},
                                 {3, Scalar::Float, 3},
                                 {4, Scalar::Float, 3}},
                      .outputs = {{0, Scalar::Float, 3},
                                  {1, Scalar::Float, 3},
                                  {2, Scalar::Float, 2},
                                  {3, Scalar::Float, 3},
                                  {4, Scalar::Float, 3},
                                  {5, Scalar::Other, 1}}}}, // TBN: a mat3 is not a vector
        {.name = "decode_table.comp",
         .expected = {.entryPoints = {{"main", Stage::Compute}},
                      .bindings = {{0, 0, DescriptorType::CombinedImageSampler},
                                   {0, 1, DescriptorType::StorageBuffer}}}},
        {.name = "bench_copy.comp", // halfway bench's yardstick copy
         .expected = {.entryPoints = {{"main", Stage::Compute}},
                      .bindings = {{0, 0, DescriptorType::StorageBuffer},
                                   {0, 1, DescriptorType::StorageBuffer}},
                      .pushConstantSize = 4}}, // uint pixels
        {.name = "gamma.comp",
         .expected = {.entryPoints = {{"main", Stage::Compute}},
                      .bindings = {{0, HW_BINDING_GAMMA_LINEAR,
                                    DescriptorType::CombinedImageSampler},
                                   {0, HW_BINDING_GAMMA_CODES, DescriptorType::StorageBuffer},
                                   {0, HW_BINDING_GAMMA_TABLE, DescriptorType::UniformTexelBuffer}},
                      .pushConstantSize = 12, // uvec2 size, float gammaValue
                      .specConstants = {{HW_SPEC_GAMMA_TRANSFER, Scalar::Int, 0},
                                        {HW_SPEC_GAMMA_GROUP_X, Scalar::UInt, 1},
                                        {HW_SPEC_GAMMA_GROUP_Y, Scalar::UInt, 1},
                                        {HW_SPEC_GAMMA_BGRA, Scalar::Bool, 0},
                                        {HW_SPEC_GAMMA_READ, Scalar::Int, HW_GAMMA_READ_HALF}}},
         .choices = {{HW_SPEC_GAMMA_TRANSFER, "transfer", kTransfers},
                     {HW_SPEC_GAMMA_GROUP_X, "workgroup width", {16}},
                     {HW_SPEC_GAMMA_GROUP_Y, "workgroup height", {16}},
                     {HW_SPEC_GAMMA_BGRA, "BGRA byte order", {0, 1}},
                     {HW_SPEC_GAMMA_READ,
                      "intermediate read",
                      {HW_GAMMA_READ_HALF, HW_GAMMA_READ_FLOAT, HW_GAMMA_READ_UNORM8}}}},
    };
    for (ModuleSlot& slot : slots) {
        auto& e = slot.expected;
        std::sort(e.bindings.begin(), e.bindings.end());
        std::sort(e.specConstants.begin(), e.specConstants.end());
        std::sort(e.inputs.begin(), e.inputs.end());
        std::sort(e.outputs.begin(), e.outputs.end());
    }
    return slots;
}

std::string bindingName(const Binding& b) {
    return "set " + std::to_string(b.set) + " binding " + std::to_string(b.binding);
}

std::string specTypeName(Scalar type) {
    return shader::typeName(type, 1);
}

// Differences between two sorted lists keyed by `key`: missing, unexpected, or different.
template <typename T, typename Key, typename Name, typename Describe>
void compareLists(std::vector<std::string>& problems, const std::vector<T>& expected,
                  const std::vector<T>& actual, bool subset, Key key, Name name,
                  Describe describe) {
    for (const T& e : expected) {
        auto found = std::find_if(actual.begin(), actual.end(),
                                  [&](const T& a) { return key(a) == key(e); });
        if (found == actual.end()) {
            if (!subset) problems.push_back(name(e) + " is missing (expected " + describe(e) + ")");
        } else if (!(*found == e)) {
            problems.push_back(name(e) + " is " + describe(*found) + ", expected " + describe(e));
        }
    }
    for (const T& a : actual)
        if (std::none_of(expected.begin(), expected.end(),
                         [&](const T& e) { return key(a) == key(e); }))
            problems.push_back(name(a) + " (" + describe(a) + ") is not in halfway's layout");
}

} // namespace

std::uint32_t forwardConstantId(std::string_view name) {
#define HW_CONSTANT_ID(id, kind, constant, value)                                                  \
    if (name == #constant) return id;
    HW_FORWARD_CONSTANTS(HW_CONSTANT_ID)
#undef HW_CONSTANT_ID
    throw std::logic_error("forward.frag has no constant " + std::string(name));
}

const std::vector<ModuleSlot>& moduleSlots() {
    static const std::vector<ModuleSlot> slots = makeSlots();
    return slots;
}

const ModuleSlot* findSlot(std::string_view name) {
    for (const ModuleSlot& slot : moduleSlots())
        if (slot.name == name) return &slot;
    return nullptr;
}

::vk::DescriptorType toVulkan(shader::DescriptorType type) {
    switch (type) {
    case DescriptorType::UniformBuffer:
        return ::vk::DescriptorType::eUniformBuffer;
    case DescriptorType::StorageBuffer:
        return ::vk::DescriptorType::eStorageBuffer;
    case DescriptorType::CombinedImageSampler:
        return ::vk::DescriptorType::eCombinedImageSampler;
    case DescriptorType::SampledImage:
        return ::vk::DescriptorType::eSampledImage;
    case DescriptorType::StorageImage:
        return ::vk::DescriptorType::eStorageImage;
    case DescriptorType::Sampler:
        return ::vk::DescriptorType::eSampler;
    case DescriptorType::UniformTexelBuffer:
        return ::vk::DescriptorType::eUniformTexelBuffer;
    case DescriptorType::StorageTexelBuffer:
        return ::vk::DescriptorType::eStorageTexelBuffer;
    case DescriptorType::Other:
        break;
    }
    throw std::logic_error("pipeline description holds a descriptor type Vulkan lacks");
}

::vk::ShaderStageFlagBits toVulkan(shader::Stage stage) {
    switch (stage) {
    case Stage::Vertex:
        return ::vk::ShaderStageFlagBits::eVertex;
    case Stage::Fragment:
        return ::vk::ShaderStageFlagBits::eFragment;
    case Stage::Compute:
        return ::vk::ShaderStageFlagBits::eCompute;
    default: // the stages halfway's pipelines do not use
        break;
    }
    throw std::logic_error("pipeline description holds a stage Vulkan lacks");
}

std::vector<::vk::DescriptorSetLayoutBinding>
layoutBindings(std::initializer_list<std::string_view> slots, std::uint32_t set) {
    std::vector<::vk::DescriptorSetLayoutBinding> out;
    for (std::string_view name : slots) {
        const ModuleSlot* slot = findSlot(name);
        if (!slot) throw std::logic_error("no module slot " + std::string(name));
        ::vk::ShaderStageFlags stage = toVulkan(slot->expected.entryPoints.front().stage);
        for (const Binding& b : slot->expected.bindings) {
            if (b.set != set) continue;
            auto found = std::find_if(out.begin(), out.end(),
                                      [&](const auto& o) { return o.binding == b.binding; });
            if (found != out.end()) {
                if (found->descriptorType != toVulkan(b.type))
                    throw std::logic_error(bindingName(b) + " has two types in " +
                                           std::string(name) + "'s pipeline");
                found->stageFlags |= stage;
            } else {
                out.push_back({.binding = b.binding,
                               .descriptorType = toVulkan(b.type),
                               .descriptorCount = 1,
                               .stageFlags = stage});
            }
        }
    }
    std::sort(out.begin(), out.end(),
              [](const auto& a, const auto& b) { return a.binding < b.binding; });
    return out;
}

std::uint32_t setCount(std::initializer_list<std::string_view> slots) {
    std::uint32_t count = 0;
    for (std::string_view name : slots)
        if (const ModuleSlot* slot = findSlot(name))
            for (const Binding& b : slot->expected.bindings)
                count = std::max(count, b.set + 1);
    return count;
}

std::vector<std::string> compareInterface(const ModuleSlot& slot, const shader::Interface& actual,
                                          bool subset) {
    std::vector<std::string> problems;
    const shader::Interface& expected = slot.expected;
    const shader::EntryPoint& entry = expected.entryPoints.front();
    auto main = std::find_if(actual.entryPoints.begin(), actual.entryPoints.end(),
                             [&](const auto& e) { return e.name == entry.name; });
    if (main == actual.entryPoints.end()) {
        problems.push_back("no entry point \"" + entry.name + "\"");
    } else if (main->stage != entry.stage) {
        // The rest of the interface follows from the stage: one message says it all.
        return {"entry point \"" + entry.name + "\" is a " + toString(main->stage) + " shader, " +
                slot.name + " must be a " + toString(entry.stage) + " shader"};
    }
    compareLists(
        problems, expected.bindings, actual.bindings, subset,
        [](const Binding& b) { return std::pair(b.set, b.binding); }, bindingName,
        [](const Binding& b) { return toString(b.type); });
    if (actual.pushConstantSize != expected.pushConstantSize)
        problems.push_back("push-constant block is " + std::to_string(actual.pushConstantSize) +
                           " bytes, expected " + std::to_string(expected.pushConstantSize));
    // A specialized variant has its constants frozen: none may remain, but none may be new.
    compareLists(
        problems, expected.specConstants, actual.specConstants, subset,
        [](const SpecConstant& s) { return s.id; },
        [](const SpecConstant& s) { return "specialization constant " + std::to_string(s.id); },
        [](const SpecConstant& s) {
            return specTypeName(s.type) + " default " + std::to_string(s.defaultBits);
        });
    auto locatedName = [](const char* what) {
        return [what](const Located& l) {
            return std::string(what) + " location " + std::to_string(l.location);
        };
    };
    auto locatedType = [](const Located& l) { return shader::typeName(l.type, l.components); };
    auto locationKey = [](const Located& l) { return l.location; };
    compareLists(problems, expected.inputs, actual.inputs, subset, locationKey,
                 locatedName("input"), locatedType);
    compareLists(problems, expected.outputs, actual.outputs, subset, locationKey,
                 locatedName("output"), locatedType);
    return problems;
}

} // namespace halfway::render
