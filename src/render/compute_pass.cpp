// Compute-pass set-up from the slot's description: the layouts and pipeline (the program), and
// the pool and sets of one pass over it.
#include "render/compute_pass.h"

#include <algorithm>
#include <map>
#include <stdexcept>

#include "base/error.h"
#include "base/text.h"
#include "render/pipeline_interface.h"
#include "shader/reflect.h"
#include "vk/descriptors.h"
#include "vk/shader_module.h"

namespace halfway::render {

ComputeProgram::ComputeProgram(const vk::Context& context, std::string_view slotName,
                               const shader::Words& module,
                               const ::vk::SpecializationInfo* specialization, bool cached)
    : slot_(slotName) {
    const ModuleSlot* slot = findSlot(slotName);
    if (!slot || slot->expected.entryPoints.front().stage != shader::Stage::Compute)
        throw std::logic_error("no compute module slot " + slot_);
    // A module from HALFWAY_SPIRV_DIR may not be the one the slot describes: say so before
    // Vulkan meets a layout the module does not fit. Bindings a specialized module dropped may
    // be absent (subset).
    const std::string file = slot_ + ".spv";
    const auto problems = compareInterface(*slot, shader::reflect(module, file), true);
    if (!problems.empty())
        throwInput(file + ": does not fit halfway's layout: " + joined(problems));
    pushSize_ = slot->expected.pushConstantSize;

    for (std::uint32_t set = 0; set < setCount({slotName}); ++set) {
        bindings_.push_back(layoutBindings({slotName}, set));
        setLayouts_.push_back(context.device.createDescriptorSetLayout(
            {.bindingCount = std::uint32_t(bindings_.back().size()),
             .pBindings = bindings_.back().data()}));
    }
    std::vector<::vk::DescriptorSetLayout> handles;
    for (const auto& layout : setLayouts_)
        handles.push_back(*layout);
    const ::vk::PushConstantRange push{
        .stageFlags = ::vk::ShaderStageFlagBits::eCompute, .offset = 0, .size = pushSize_};
    layout_ = context.device.createPipelineLayout({.setLayoutCount = std::uint32_t(handles.size()),
                                                   .pSetLayouts = handles.data(),
                                                   .pushConstantRangeCount = pushSize_ ? 1u : 0u,
                                                   .pPushConstantRanges = &push});
    const auto shader = vk::createShaderModule(context, module);
    const ::vk::ComputePipelineCreateInfo info{
        .stage = {.stage = ::vk::ShaderStageFlagBits::eCompute,
                  .module = *shader,
                  .pName = "main",
                  .pSpecializationInfo = specialization},
        .layout = *layout_};
    pipeline_ = cached ? context.device.createComputePipeline(context.pipelineCache, info)
                       : context.device.createComputePipeline(nullptr, info);
}

ComputePass::ComputePass(const vk::Context& context, std::string_view slot,
                         const shader::Words& module, std::span<const ComputeResource> resources,
                         const ::vk::SpecializationInfo* specialization)
    : ComputePass(context,
                  std::make_shared<const ComputeProgram>(context, slot, module, specialization),
                  resources) {}

ComputePass::ComputePass(const vk::Context& context, std::shared_ptr<const ComputeProgram> program,
                         std::span<const ComputeResource> resources)
    : program_(std::move(program)) {
    const auto& bindings = program_->bindings();
    const std::string& slot = program_->slot();
    std::map<::vk::DescriptorType, std::uint32_t> counts;
    for (const auto& set : bindings)
        for (const auto& b : set)
            counts[b.descriptorType] += b.descriptorCount;
    std::vector<::vk::DescriptorSetLayout> handles;
    for (const auto& layout : program_->setLayouts())
        handles.push_back(*layout);
    if (!handles.empty()) {
        std::vector<::vk::DescriptorPoolSize> sizes;
        for (const auto& [type, count] : counts)
            sizes.push_back({type, count});
        pool_ = context.device.createDescriptorPool(
            {.flags = ::vk::DescriptorPoolCreateFlagBits::eFreeDescriptorSet,
             .maxSets = std::uint32_t(handles.size()),
             .poolSizeCount = std::uint32_t(sizes.size()),
             .pPoolSizes = sizes.data()});
        sets_ = context.device.allocateDescriptorSets(
            {.descriptorPool = *pool_,
             .descriptorSetCount = std::uint32_t(handles.size()),
             .pSetLayouts = handles.data()});
    }
    for (std::uint32_t set = 0; set < bindings.size(); ++set) {
        vk::DescriptorWriter writer;
        for (const auto& b : bindings[set]) {
            auto resource = std::find_if(resources.begin(), resources.end(), [&](const auto& r) {
                return r.set == set && r.binding == b.binding;
            });
            if (resource == resources.end())
                throw std::logic_error(slot + ": no resource for set " + std::to_string(set) +
                                       " binding " + std::to_string(b.binding));
            switch (b.descriptorType) {
            case ::vk::DescriptorType::eCombinedImageSampler:
                writer.writeImage(b.binding, b.descriptorType, resource->image.sampler,
                                  resource->image.imageView, resource->image.imageLayout);
                break;
            case ::vk::DescriptorType::eUniformBuffer:
            case ::vk::DescriptorType::eStorageBuffer:
                writer.writeBuffer(b.binding, b.descriptorType, resource->buffer.buffer,
                                   resource->buffer.range, resource->buffer.offset);
                break;
            case ::vk::DescriptorType::eUniformTexelBuffer:
                writer.writeTexelBuffer(b.binding, b.descriptorType, resource->texelBuffer);
                break;
            default:
                throw std::logic_error(slot + ": no compute resource for descriptor type " +
                                       ::vk::to_string(b.descriptorType));
            }
        }
        writer.update(context.device, *sets_[set]);
    }
}

void ComputePass::dispatch(const ::vk::raii::CommandBuffer& cmd, std::uint32_t groupsX,
                           std::uint32_t groupsY, std::uint32_t groupsZ,
                           std::span<const std::byte> push) const {
    if (push.size() != program_->pushConstantSize())
        throw std::logic_error(program_->slot() + ": " + std::to_string(push.size()) +
                               " bytes of push constants, the slot has " +
                               std::to_string(program_->pushConstantSize()));
    const ::vk::PipelineLayout layout = *program_->layout();
    cmd.bindPipeline(::vk::PipelineBindPoint::eCompute, *program_->pipeline());
    std::vector<::vk::DescriptorSet> sets;
    for (const auto& set : sets_)
        sets.push_back(*set);
    if (!sets.empty())
        cmd.bindDescriptorSets(::vk::PipelineBindPoint::eCompute, layout, 0, sets, {});
    if (!push.empty())
        cmd.pushConstants<std::byte>(
            layout, ::vk::ShaderStageFlagBits::eCompute, 0,
            ::vk::ArrayProxy<const std::byte>(std::uint32_t(push.size()), push.data()));
    cmd.dispatch(groupsX, groupsY, groupsZ);
}

} // namespace halfway::render
