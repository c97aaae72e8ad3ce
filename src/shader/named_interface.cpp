// A learner's module by name through SPIRV-Cross, and its decorations rewritten word by word.
#include "shader/named_interface.h"

#include <algorithm>
#include <exception>
#include <set>

#include <spirv_cross/spirv_cross.hpp>

#include "base/error.h"

namespace halfway::shader {
namespace {

using spirv_cross::Resource;
using spirv_cross::SPIRType;

// Only the 32-bit kinds (unlike reflect.cpp's scalarOf, which sorts every width): halfway writes
// 32-bit values, so a double, an int64 or a half is a type it does not feed.
Scalar scalarKind(const SPIRType& type) {
    switch (type.basetype) {
    case SPIRType::Boolean:
        return Scalar::Bool;
    case SPIRType::Int:
        return Scalar::Int;
    case SPIRType::UInt:
        return Scalar::UInt;
    case SPIRType::Float:
        return Scalar::Float;
    default:
        return Scalar::Other;
    }
}

NamedType namedType(const SPIRType& type) {
    NamedType out{.scalar = scalarKind(type), .vecsize = type.vecsize, .columns = type.columns};
    if (!type.array.empty()) {
        out.arraySize = type.array_size_literal.back() ? type.array.back() : 0;
        out.nestedArray = type.array.size() > 1;
        if (!type.array_size_literal.back()) out.scalar = Scalar::Other; // sized by a constant
    }
    return out;
}

// Locations a varying of `type` takes: a column each, times the array's length.
std::uint32_t locationCount(const NamedType& type) {
    return type.columns * std::max<std::uint32_t>(type.arraySize, 1);
}

class NamedReflection {
  public:
    NamedReflection(const Words& module) : compiler_(module) {
        const auto entries = compiler_.get_entry_points_and_stages();
        if (entries.empty()) return;
        const spirv_cross::EntryPoint& entry = entries.front();
        compiler_.set_entry_point(entry.name, entry.execution_model);
        out_.stage = entry.execution_model == spv::ExecutionModelVertex      ? Stage::Vertex
                     : entry.execution_model == spv::ExecutionModelFragment  ? Stage::Fragment
                     : entry.execution_model == spv::ExecutionModelGLCompute ? Stage::Compute
                                                                             : Stage::Other;
        // Every declared resource, used or not: the learner's declaration is what is checked.
        const spirv_cross::ShaderResources r = compiler_.get_shader_resources();
        for (const Resource& block : r.uniform_buffers)
            out_.uniformBlocks.push_back(blockOf(block));
        addResources(r.storage_buffers, DescriptorType::StorageBuffer);
        addResources(r.sampled_images, DescriptorType::CombinedImageSampler);
        addResources(r.separate_samplers, DescriptorType::Sampler);
        addResources(r.separate_images, DescriptorType::SampledImage);
        addResources(r.storage_images, DescriptorType::StorageImage);
        addResources(r.subpass_inputs, DescriptorType::Other);
        addResources(r.acceleration_structures, DescriptorType::Other);
        for (const Resource& push : r.push_constant_buffers)
            out_.pushConstantSize += std::uint32_t(
                compiler_.get_declared_struct_size(compiler_.get_type(push.base_type_id)));
        addVaryings(out_.inputs, r.stage_inputs);
        addVaryings(out_.outputs, r.stage_outputs);
        for (const spirv_cross::SpecializationConstant& c :
             compiler_.get_specialization_constants()) {
            const spirv_cross::SPIRConstant& value = compiler_.get_constant(c.id);
            const SPIRType& type = compiler_.get_type(value.constant_type);
            out_.constants.push_back(
                {.name = compiler_.get_name(c.id),
                 .constantId = c.constant_id,
                 .type = type.vecsize == 1 && type.columns == 1 ? scalarKind(type) : Scalar::Other,
                 .defaultBits = value.scalar()});
        }
    }
    NamedInterface result() && { return std::move(out_); }

  private:
    NamedBlock blockOf(const Resource& resource) {
        const SPIRType& type = compiler_.get_type(resource.base_type_id);
        NamedBlock block{.variable = resource.id,
                         .typeName = compiler_.get_name(resource.base_type_id),
                         .size = std::uint32_t(compiler_.get_declared_struct_size(type))};
        for (std::uint32_t i = 0; i < type.member_types.size(); ++i) {
            const SPIRType& member = compiler_.get_type(type.member_types[i]);
            NamedMember m{.name = compiler_.get_member_name(resource.base_type_id, i),
                          .type = namedType(member),
                          .offset = compiler_.type_struct_member_offset(type, i)};
            if (member.basetype == SPIRType::Struct) m.type.scalar = Scalar::Other;
            if (!member.array.empty())
                m.arrayStride = compiler_.type_struct_member_array_stride(type, i);
            if (member.columns > 1)
                m.matrixStride = compiler_.type_struct_member_matrix_stride(type, i);
            block.members.push_back(std::move(m));
        }
        return block;
    }

    void addResources(const spirv_cross::SmallVector<Resource>& list, DescriptorType type) {
        for (const Resource& r : list) {
            const SPIRType& t = compiler_.get_type(r.type_id);
            const bool sampler2D = type == DescriptorType::CombinedImageSampler &&
                                   t.image.dim == spv::Dim2D && !t.image.arrayed &&
                                   !t.image.depth && !t.image.ms && t.array.empty();
            out_.resources.push_back({.variable = r.id,
                                      .name = compiler_.get_name(r.id),
                                      .type = type,
                                      .sampler2D = sampler2D});
        }
    }

    void addVaryings(std::vector<NamedVarying>& list,
                     const spirv_cross::SmallVector<Resource>& in) {
        for (const Resource& r : in) {
            const SPIRType& type = compiler_.get_type(r.type_id);
            const bool block =
                type.basetype == SPIRType::Struct &&
                compiler_.get_decoration_bitset(r.base_type_id).get(spv::DecorationBlock);
            std::uint32_t location = compiler_.get_decoration(r.id, spv::DecorationLocation);
            if (!block) {
                list.push_back(
                    {.name = compiler_.get_name(r.id),
                     .type = type.basetype == SPIRType::Struct ? NamedType{} : namedType(type),
                     .location = location,
                     .variable = r.id});
                continue;
            }
            const SPIRType& base = compiler_.get_type(r.base_type_id);
            for (std::uint32_t i = 0; i < base.member_types.size(); ++i) {
                const SPIRType& member = compiler_.get_type(base.member_types[i]);
                if (compiler_.has_member_decoration(r.base_type_id, i, spv::DecorationLocation))
                    location =
                        compiler_.get_member_decoration(r.base_type_id, i, spv::DecorationLocation);
                NamedVarying v{.name = compiler_.get_member_name(r.base_type_id, i),
                               .type = member.basetype == SPIRType::Struct ? NamedType{}
                                                                           : namedType(member),
                               .location = location,
                               .variable = r.id,
                               .inBlock = true,
                               .blockType = r.base_type_id,
                               .member = i};
                location += locationCount(v.type);
                list.push_back(std::move(v));
            }
        }
    }

    spirv_cross::Compiler compiler_;
    NamedInterface out_;
};

constexpr std::uint32_t kOpDecorate = 71;
constexpr std::uint32_t kOpMemberDecorate = 72;
constexpr std::uint32_t kDecorationLocation = 30;
constexpr std::uint32_t kDecorationBinding = 33;
constexpr std::uint32_t kDecorationDescriptorSet = 34;

} // namespace

std::string toString(const NamedType& type) {
    std::string text;
    if (type.scalar == Scalar::Other) {
        text = "a type halfway does not feed";
    } else if (type.columns > 1) {
        text = "mat" + std::to_string(type.columns) +
               (type.vecsize == type.columns ? "" : "x" + std::to_string(type.vecsize));
    } else {
        text = typeName(type.scalar, type.vecsize);
    }
    if (type.arraySize > 0) text += "[" + std::to_string(type.arraySize) + "]";
    if (type.nestedArray) text += "[]";
    return text;
}

NamedInterface reflectNamed(const Words& module, const std::string& name) {
    try {
        return NamedReflection(module).result();
    } catch (const std::exception& e) {
        throwInput(name + ": SPIRV-Cross cannot reflect the module: " + e.what());
    }
}

Words relocate(const Words& module, const Relocation& relocation) {
    Words out(module.begin(), module.begin() + std::min<std::size_t>(5, module.size()));
    // A variable located at ~0u loses its Location: a block whose members get theirs.
    std::set<std::uint32_t> stripVariables;
    for (const auto& [variable, location] : relocation.variableLocations)
        if (location == ~0u) stripVariables.insert(variable);
    bool inserted = false;
    auto insertMembers = [&] {
        if (inserted) return;
        inserted = true;
        for (const auto& [key, location] : relocation.memberLocations) {
            out.push_back((5u << 16) | kOpMemberDecorate);
            out.push_back(key.first);
            out.push_back(key.second);
            out.push_back(kDecorationLocation);
            out.push_back(location);
        }
    };
    for (std::size_t at = 5; at < module.size();) {
        const std::uint32_t count = module[at] >> 16, opcode = module[at] & 0xffff;
        if (count == 0 || at + count > module.size())
            throw std::logic_error("relocate: bad module");
        Words instruction(module.begin() + std::ptrdiff_t(at),
                          module.begin() + std::ptrdiff_t(at + count));
        at += count;
        // The members' decorations go first among the annotations, which precede every type.
        if (opcode == kOpDecorate || opcode == kOpMemberDecorate) insertMembers();
        if (opcode == kOpDecorate && count >= 4) {
            const std::uint32_t target = instruction[1], decoration = instruction[2];
            if (decoration == kDecorationLocation) {
                if (stripVariables.count(target)) continue;
                if (auto found = relocation.variableLocations.find(target);
                    found != relocation.variableLocations.end())
                    instruction[3] = found->second;
            }
            if (auto found = relocation.descriptors.find(target);
                found != relocation.descriptors.end()) {
                if (decoration == kDecorationDescriptorSet) instruction[3] = found->second.first;
                if (decoration == kDecorationBinding) instruction[3] = found->second.second;
            }
        }
        if (opcode == kOpMemberDecorate && count >= 5 && instruction[3] == kDecorationLocation &&
            relocation.memberLocations.count({instruction[1], instruction[2]}))
            continue; // replaced by the inserted one
        out.insert(out.end(), instruction.begin(), instruction.end());
    }
    return out;
}

} // namespace halfway::shader
