// A small reflection pass over SPIRV-Tools' binary parser: the instructions that declare a
// module's interface are collected, then types are resolved through their result ids.
#include "shader/reflect.h"

#include <algorithm>
#include <map>
#include <optional>
#include <set>

#include <spirv-tools/libspirv.h>
#include <spirv/unified1/spirv.hpp>

#include "base/error.h"

namespace halfway::shader {
namespace {

struct Instruction {
    spv::Op op;
    std::vector<std::uint32_t> words; // words[0] is the opcode word
};

// A literal string operand starting at word `first`: packed little-endian, NUL-terminated.
std::string literalString(const std::vector<std::uint32_t>& words, std::size_t first) {
    std::string text;
    for (std::size_t w = first; w < words.size(); ++w)
        for (int byte = 0; byte < 4; ++byte) {
            char c = char((words[w] >> (8 * byte)) & 0xffu);
            if (c == '\0') return text;
            text += c;
        }
    return text;
}

Stage stageOf(std::uint32_t model) {
    switch (spv::ExecutionModel(model)) {
    case spv::ExecutionModelVertex:
        return Stage::Vertex;
    case spv::ExecutionModelTessellationControl:
        return Stage::TessellationControl;
    case spv::ExecutionModelTessellationEvaluation:
        return Stage::TessellationEvaluation;
    case spv::ExecutionModelGeometry:
        return Stage::Geometry;
    case spv::ExecutionModelFragment:
        return Stage::Fragment;
    case spv::ExecutionModelGLCompute:
        return Stage::Compute;
    case spv::ExecutionModelTaskEXT:
    case spv::ExecutionModelTaskNV:
        return Stage::Task;
    case spv::ExecutionModelMeshEXT:
    case spv::ExecutionModelMeshNV:
        return Stage::Mesh;
    case spv::ExecutionModelRayGenerationKHR:
    case spv::ExecutionModelIntersectionKHR:
    case spv::ExecutionModelAnyHitKHR:
    case spv::ExecutionModelClosestHitKHR:
    case spv::ExecutionModelMissKHR:
    case spv::ExecutionModelCallableKHR:
        return Stage::RayTracing;
    default:
        return Stage::Other;
    }
}

// The module's declarations indexed by result id.
class Module {
  public:
    explicit Module(const std::vector<Instruction>& instructions) {
        for (const Instruction& in : instructions) {
            const auto& w = in.words;
            switch (in.op) {
            case spv::OpDecorate:
                if (w.size() >= 3) decorations_[w[1]][w[2]] = w.size() >= 4 ? w[3] : 0;
                break;
            case spv::OpMemberDecorate:
                if (w.size() >= 4)
                    memberDecorations_[{w[1], w[2]}][w[3]] = w.size() >= 5 ? w[4] : 0;
                break;
            case spv::OpTypeBool:
            case spv::OpTypeInt:
            case spv::OpTypeFloat:
            case spv::OpTypeVector:
            case spv::OpTypeMatrix:
            case spv::OpTypeImage:
            case spv::OpTypeSampler:
            case spv::OpTypeSampledImage:
            case spv::OpTypeArray:
            case spv::OpTypeRuntimeArray:
            case spv::OpTypeStruct:
                if (w.size() >= 2) types_[w[1]] = &in;
                break;
            case spv::OpTypePointer:
                if (w.size() >= 4) pointers_[w[1]] = w[3];
                break;
            case spv::OpConstant:
                if (w.size() >= 4) constants_[w[2]] = w[3];
                break;
            default:
                break;
            }
        }
    }

    std::optional<std::uint32_t> decoration(std::uint32_t id, spv::Decoration d) const {
        auto found = decorations_.find(id);
        if (found == decorations_.end()) return std::nullopt;
        auto value = found->second.find(d);
        if (value == found->second.end()) return std::nullopt;
        return value->second;
    }
    std::optional<std::uint32_t> memberDecoration(std::uint32_t id, std::uint32_t member,
                                                  spv::Decoration d) const {
        auto found = memberDecorations_.find({id, member});
        if (found == memberDecorations_.end()) return std::nullopt;
        auto value = found->second.find(d);
        if (value == found->second.end()) return std::nullopt;
        return value->second;
    }
    const Instruction* type(std::uint32_t id) const {
        auto found = types_.find(id);
        return found == types_.end() ? nullptr : found->second;
    }
    std::uint32_t pointee(std::uint32_t pointer) const {
        auto found = pointers_.find(pointer);
        return found == pointers_.end() ? 0 : found->second;
    }

    Scalar scalarOf(std::uint32_t id) const {
        const Instruction* t = type(id);
        if (!t) return Scalar::Other;
        switch (t->op) {
        case spv::OpTypeBool:
            return Scalar::Bool;
        case spv::OpTypeInt:
            return t->words.size() >= 4 && t->words[3] ? Scalar::Int : Scalar::UInt;
        case spv::OpTypeFloat:
            return Scalar::Float;
        default:
            return Scalar::Other;
        }
    }

    // A located variable's type: a scalar or a vector of one.
    Located located(std::uint32_t location, std::uint32_t typeId) const {
        const Instruction* t = type(typeId);
        if (t && t->op == spv::OpTypeVector && t->words.size() >= 4)
            return {location, scalarOf(t->words[2]), t->words[3]};
        return {location, scalarOf(typeId), 1};
    }

    // A located variable, or each element of a located array of scalars or vectors (one
    // location each; an array whose length is not a plain constant counts as one).
    std::vector<Located> locatedArray(std::uint32_t location, std::uint32_t typeId) const {
        const Instruction* t = type(typeId);
        if (t && t->op == spv::OpTypeArray && t->words.size() >= 4) {
            auto length = constants_.find(t->words[3]);
            if (length != constants_.end() && length->second <= 64) {
                std::vector<Located> elements;
                for (std::uint32_t i = 0; i < length->second; ++i)
                    elements.push_back(located(location + i, t->words[2]));
                return elements;
            }
        }
        return {located(location, typeId)};
    }

    // A descriptor variable's type after arrays of descriptors are unwrapped.
    DescriptorType descriptorType(std::uint32_t typeId, spv::StorageClass storage) const {
        const Instruction* t = type(typeId);
        for (int depth = 0; t && (t->op == spv::OpTypeArray || t->op == spv::OpTypeRuntimeArray);
             ++depth)
            t = depth < 64 && t->words.size() >= 3 ? type(t->words[2]) : nullptr;
        if (!t) return DescriptorType::Other;
        if (storage == spv::StorageClassStorageBuffer) return DescriptorType::StorageBuffer;
        if (storage == spv::StorageClassUniform) {
            if (decoration(t->words[1], spv::DecorationBufferBlock))
                return DescriptorType::StorageBuffer;
            return DescriptorType::UniformBuffer;
        }
        switch (t->op) {
        case spv::OpTypeSampledImage:
            return DescriptorType::CombinedImageSampler;
        case spv::OpTypeSampler:
            return DescriptorType::Sampler;
        case spv::OpTypeImage: {
            if (t->words.size() < 8) return DescriptorType::Other;
            bool buffer = t->words[3] == spv::DimBuffer;
            if (t->words[7] == 2)
                return buffer ? DescriptorType::StorageTexelBuffer : DescriptorType::StorageImage;
            return buffer ? DescriptorType::UniformTexelBuffer : DescriptorType::SampledImage;
        }
        default:
            return DescriptorType::Other;
        }
    }

    // Bytes a value of the type occupies under its explicit layout decorations; `matrixStride`
    // comes from the enclosing struct member.
    // Types nest at most `depth` deep: a module that was not validated may hold a cycle.
    std::uint32_t size(std::uint32_t typeId, std::uint32_t matrixStride = 0, int depth = 64) const {
        const Instruction* t = type(typeId);
        if (!t || depth == 0) return 0;
        const auto& w = t->words;
        const std::size_t needed = t->op == spv::OpTypeBool                               ? 2
                                   : t->op == spv::OpTypeInt || t->op == spv::OpTypeFloat ? 3
                                                                                          : 4;
        if (t->op != spv::OpTypeStruct && w.size() < needed) return 0;
        switch (t->op) {
        case spv::OpTypeBool:
            return 4;
        case spv::OpTypeInt:
        case spv::OpTypeFloat:
            return w[2] / 8;
        case spv::OpTypeVector:
            return w[3] * size(w[2], 0, depth - 1);
        case spv::OpTypeMatrix:
            return w[3] * (matrixStride ? matrixStride : size(w[2], 0, depth - 1));
        case spv::OpTypeArray: {
            auto length = constants_.find(w[3]);
            std::uint32_t stride = decoration(w[1], spv::DecorationArrayStride)
                                       .value_or(size(w[2], matrixStride, depth - 1));
            return length == constants_.end() ? 0 : length->second * stride;
        }
        case spv::OpTypeStruct: {
            std::uint32_t end = 0;
            for (std::uint32_t m = 0; m + 2 < w.size(); ++m) {
                std::uint32_t offset =
                    memberDecoration(w[1], m, spv::DecorationOffset).value_or(end);
                std::uint32_t stride =
                    memberDecoration(w[1], m, spv::DecorationMatrixStride).value_or(0);
                end = std::max(end, offset + size(w[m + 2], stride, depth - 1));
            }
            return end;
        }
        default:
            return 0;
        }
    }

  private:
    std::map<std::uint32_t, std::map<std::uint32_t, std::uint32_t>> decorations_;
    std::map<std::pair<std::uint32_t, std::uint32_t>, std::map<std::uint32_t, std::uint32_t>>
        memberDecorations_;
    std::map<std::uint32_t, const Instruction*> types_;
    std::map<std::uint32_t, std::uint32_t> pointers_;
    std::map<std::uint32_t, std::uint32_t> constants_;
};

spv_result_t collect(void* user, const spv_parsed_instruction_t* parsed) {
    auto* instructions = static_cast<std::vector<Instruction>*>(user);
    instructions->push_back(
        {spv::Op(parsed->opcode), {parsed->words, parsed->words + parsed->num_words}});
    return SPV_SUCCESS;
}

} // namespace

Interface reflect(const Words& module, const std::string& name) {
    std::vector<Instruction> instructions;
    spv_context context = spvContextCreate(SPV_ENV_VULKAN_1_3);
    spv_diagnostic diagnostic = nullptr;
    spv_result_t result = spvBinaryParse(context, &instructions, module.data(), module.size(),
                                         nullptr, collect, &diagnostic);
    std::string message = diagnostic && diagnostic->error ? diagnostic->error : "";
    spvDiagnosticDestroy(diagnostic);
    spvContextDestroy(context);
    if (result != SPV_SUCCESS)
        throwInput(name + ": does not parse as SPIR-V (" +
                   (message.empty() ? "code " + std::to_string(int(result)) : message) + ")");

    Module types(instructions);
    Interface out;
    for (const Instruction& in : instructions) {
        const auto& w = in.words;
        switch (in.op) {
        case spv::OpEntryPoint:
            if (w.size() >= 4) out.entryPoints.push_back({literalString(w, 3), stageOf(w[1])});
            break;
        case spv::OpSpecConstantTrue:
        case spv::OpSpecConstantFalse:
        case spv::OpSpecConstant: {
            if (w.size() < 3) break;
            auto id = types.decoration(w[2], spv::DecorationSpecId);
            if (!id) break;
            std::uint32_t bits = in.op == spv::OpSpecConstantTrue    ? 1
                                 : in.op == spv::OpSpecConstantFalse ? 0
                                 : w.size() >= 4                     ? w[3]
                                                                     : 0;
            out.specConstants.push_back({*id, types.scalarOf(w[1]), bits});
            break;
        }
        case spv::OpVariable: {
            if (w.size() < 4) break;
            auto storage = spv::StorageClass(w[3]);
            std::uint32_t pointee = types.pointee(w[1]);
            if (storage == spv::StorageClassPushConstant) {
                out.pushConstantSize += types.size(pointee);
            } else if (storage == spv::StorageClassInput || storage == spv::StorageClassOutput) {
                auto location = types.decoration(w[2], spv::DecorationLocation);
                if (!location) break; // built-ins and blocks of built-ins
                auto& list = storage == spv::StorageClassInput ? out.inputs : out.outputs;
                // An array of scalars or vectors takes one location per element.
                for (const Located& element : types.locatedArray(*location, pointee))
                    list.push_back(element);
            } else if (storage == spv::StorageClassUniformConstant ||
                       storage == spv::StorageClassUniform ||
                       storage == spv::StorageClassStorageBuffer) {
                auto set = types.decoration(w[2], spv::DecorationDescriptorSet);
                auto binding = types.decoration(w[2], spv::DecorationBinding);
                if (set && binding)
                    out.bindings.push_back(
                        {*set, *binding, types.descriptorType(pointee, storage)});
            }
            break;
        }
        default:
            break;
        }
    }
    std::sort(out.entryPoints.begin(), out.entryPoints.end());
    std::sort(out.bindings.begin(), out.bindings.end());
    std::sort(out.specConstants.begin(), out.specConstants.end());
    // glslang declares a local_size_*_id constant twice with the same SpecId: one constant.
    out.specConstants.erase(std::unique(out.specConstants.begin(), out.specConstants.end()),
                            out.specConstants.end());
    std::sort(out.inputs.begin(), out.inputs.end());
    std::sort(out.outputs.begin(), out.outputs.end());
    return out;
}

std::string toString(Stage stage) {
    switch (stage) {
    case Stage::Vertex:
        return "vertex";
    case Stage::TessellationControl:
        return "tessellation control";
    case Stage::TessellationEvaluation:
        return "tessellation evaluation";
    case Stage::Geometry:
        return "geometry";
    case Stage::Fragment:
        return "fragment";
    case Stage::Compute:
        return "compute";
    case Stage::Task:
        return "task";
    case Stage::Mesh:
        return "mesh";
    case Stage::RayTracing:
        return "ray tracing";
    case Stage::Other:
        break;
    }
    return "other";
}

std::string toString(DescriptorType type) {
    switch (type) {
    case DescriptorType::UniformBuffer:
        return "uniform buffer";
    case DescriptorType::StorageBuffer:
        return "storage buffer";
    case DescriptorType::CombinedImageSampler:
        return "combined image sampler";
    case DescriptorType::SampledImage:
        return "sampled image";
    case DescriptorType::StorageImage:
        return "storage image";
    case DescriptorType::Sampler:
        return "sampler";
    case DescriptorType::UniformTexelBuffer:
        return "uniform texel buffer";
    case DescriptorType::StorageTexelBuffer:
        return "storage texel buffer";
    case DescriptorType::Other:
        break;
    }
    return "other descriptor";
}

std::string typeName(Scalar type, std::uint32_t components) {
    const char* scalar[] = {"bool", "int", "uint", "float", "other"};
    const char* prefix[] = {"b", "i", "u", "", "other"};
    if (components <= 1) return scalar[int(type)];
    return std::string(prefix[int(type)]) + "vec" + std::to_string(components);
}

} // namespace halfway::shader
