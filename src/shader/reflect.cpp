// A module's interface through SPIRV-Cross's reflection. SPIRV-Cross trusts its input (its parser
// can crash on words that merely split into instructions), so it is given only a module that
// SPIRV-Tools' validator accepts; one it still cannot reflect is bad input too.
#include "shader/reflect.h"

#include <algorithm>
#include <map>
#include <optional>

#include <spirv-tools/libspirv.h>
#include <spirv_cross/spirv_cross.hpp>

#include "base/error.h"

namespace halfway::shader {
namespace {

using spirv_cross::Resource;
using spirv_cross::SPIRType;

// Says why the words do not split into SPIR-V instructions; empty when they do.
std::string parseError(const Words& module) {
    spv_context context = spvContextCreate(SPV_ENV_VULKAN_1_3);
    spv_diagnostic diagnostic = nullptr;
    spv_result_t result = spvBinaryParse(context, nullptr, module.data(), module.size(), nullptr,
                                         nullptr, &diagnostic);
    std::string message = diagnostic && diagnostic->error ? diagnostic->error : "";
    spvDiagnosticDestroy(diagnostic);
    spvContextDestroy(context);
    if (result == SPV_SUCCESS) return "";
    return message.empty() ? "code " + std::to_string(int(result)) : message;
}

// The validator's messages (each a line of text, then the instruction) joined with "; ".
std::string oneLine(const std::string& text) {
    std::string line;
    std::size_t start = 0;
    while (start < text.size()) {
        std::size_t end = std::min(text.find('\n', start), text.size());
        std::string part = text.substr(start, end - start);
        part.erase(0, part.find_first_not_of(' '));
        if (!part.empty()) line += (line.empty() ? "" : "; ") + part;
        start = end + 1;
    }
    return line;
}

Stage stageOf(spv::ExecutionModel model) {
    switch (model) {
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

// Integers of every width by signedness, floats of every width as Float.
Scalar scalarOf(const SPIRType& type) {
    switch (type.basetype) {
    case SPIRType::Boolean:
        return Scalar::Bool;
    case SPIRType::SByte:
    case SPIRType::Short:
    case SPIRType::Int:
    case SPIRType::Int64:
        return Scalar::Int;
    case SPIRType::UByte:
    case SPIRType::UShort:
    case SPIRType::UInt:
    case SPIRType::UInt64:
        return Scalar::UInt;
    case SPIRType::Half:
    case SPIRType::Float:
    case SPIRType::Double:
        return Scalar::Float;
    default:
        return Scalar::Other;
    }
}

// A located scalar or vector takes one location, and so does anything else (a matrix, a struct)
// as one location of kind Other; an array takes one location per element, unless its length is
// a specialization constant or over 64, when it counts as one.
void addLocated(std::vector<Located>& list, std::uint32_t location, const SPIRType& type) {
    auto element = [&](std::uint32_t at, bool nested) -> Located {
        if (nested || type.columns != 1) return {at, Scalar::Other, 1};
        return {at, scalarOf(type), type.vecsize};
    };
    if (type.array.empty()) {
        list.push_back(element(location, false));
    } else if (!type.array_size_literal.back() || type.array.back() > 64) {
        list.push_back({location, Scalar::Other, 1});
    } else {
        // SPIRV-Cross keeps the outermost length last: more lengths mean elements are arrays.
        for (std::uint32_t i = 0; i < type.array.back(); ++i)
            list.push_back(element(location + i, type.array.size() > 1));
    }
}

// SPIRV-Cross answers for one entry point at a time; a module with several declares what any of
// them uses, so each entry point's resources are gathered, each variable once (by its id).
class Reflection {
  public:
    explicit Reflection(const Words& module) : compiler_(module) {
        for (const spirv_cross::EntryPoint& entry : compiler_.get_entry_points_and_stages()) {
            interface_.entryPoints.push_back({entry.name, stageOf(entry.execution_model)});
            compiler_.set_entry_point(entry.name, entry.execution_model);
            gather(compiler_.get_shader_resources());
        }
        for (const auto& [id, typeId] : pushConstants_) {
            const SPIRType& block = compiler_.get_type(typeId);
            if (!block.member_types.empty())
                interface_.pushConstantSize +=
                    std::uint32_t(compiler_.get_declared_struct_size(block));
        }
        for (const auto& [id, typeId] : inputs_)
            addLocated(interface_.inputs, compiler_.get_decoration(id, spv::DecorationLocation),
                       compiler_.get_type(typeId));
        for (const auto& [id, typeId] : outputs_)
            addLocated(interface_.outputs, compiler_.get_decoration(id, spv::DecorationLocation),
                       compiler_.get_type(typeId));
        for (const auto& [id, binding] : bindings_)
            interface_.bindings.push_back(binding);
        for (const spirv_cross::SpecializationConstant& constant :
             compiler_.get_specialization_constants()) {
            const spirv_cross::SPIRConstant& value = compiler_.get_constant(constant.id);
            interface_.specConstants.push_back({constant.constant_id,
                                                scalarOf(compiler_.get_type(value.constant_type)),
                                                value.scalar()});
        }
    }

    Interface interface() && { return std::move(interface_); }

  private:
    void gather(const spirv_cross::ShaderResources& resources) {
        addBindings(resources.uniform_buffers, DescriptorType::UniformBuffer);
        addBindings(resources.storage_buffers, DescriptorType::StorageBuffer);
        addBindings(resources.sampled_images, DescriptorType::CombinedImageSampler);
        addBindings(resources.separate_samplers, DescriptorType::Sampler);
        addBindings(resources.separate_images, DescriptorType::SampledImage,
                    DescriptorType::UniformTexelBuffer);
        addBindings(resources.storage_images, DescriptorType::StorageImage,
                    DescriptorType::StorageTexelBuffer);
        // An input attachment has no type of its own in Interface: it is the storage image its
        // declaration (Sampled 2) makes it.
        addBindings(resources.subpass_inputs, DescriptorType::StorageImage);
        addBindings(resources.acceleration_structures, DescriptorType::Other);
        for (const Resource& r : resources.push_constant_buffers)
            pushConstants_.emplace(r.id, r.base_type_id);
        // Built-ins, and blocks whose members carry the locations, have none of their own.
        for (const Resource& r : resources.stage_inputs)
            if (compiler_.has_decoration(r.id, spv::DecorationLocation))
                inputs_.emplace(r.id, r.type_id);
        for (const Resource& r : resources.stage_outputs)
            if (compiler_.has_decoration(r.id, spv::DecorationLocation))
                outputs_.emplace(r.id, r.type_id);
    }

    // Descriptors that declare both a set and a binding; `texel` is the type when the image's
    // dimension is Buffer.
    void addBindings(const spirv_cross::SmallVector<Resource>& resources, DescriptorType type,
                     std::optional<DescriptorType> texel = std::nullopt) {
        for (const Resource& r : resources) {
            if (!compiler_.has_decoration(r.id, spv::DecorationDescriptorSet) ||
                !compiler_.has_decoration(r.id, spv::DecorationBinding))
                continue;
            const bool buffer = compiler_.get_type(r.type_id).image.dim == spv::DimBuffer;
            bindings_.emplace(r.id,
                              Binding{compiler_.get_decoration(r.id, spv::DecorationDescriptorSet),
                                      compiler_.get_decoration(r.id, spv::DecorationBinding),
                                      texel && buffer ? *texel : type});
        }
    }

    spirv_cross::Compiler compiler_;
    Interface interface_;
    // Variable ids, to their binding or their type.
    std::map<std::uint32_t, Binding> bindings_;
    std::map<std::uint32_t, spirv_cross::TypeID> pushConstants_, inputs_, outputs_;
};

} // namespace

Interface reflect(const Words& module, const std::string& name) {
    if (std::string error = parseError(module); !error.empty())
        throwInput(name + ": does not parse as SPIR-V (" + error + ")");
    if (std::string invalid = validate(module); !invalid.empty())
        throwInput(name + ": cannot be reflected, SPIRV-Cross needs a valid module (" +
                   oneLine(invalid) + ")");
    Interface out;
    try {
        out = Reflection(module).interface();
    } catch (const spirv_cross::CompilerError& e) {
        throwInput(name + ": SPIRV-Cross cannot reflect it (" + e.what() + ")");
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
