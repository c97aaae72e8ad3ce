// Gamma pass set-up: one sampled image in, one storage buffer out, specialized pipeline.
#include "render/gamma_pass.h"

#include <cstddef>

#include "render/pipeline_interface.h"
#include "shading.h"
#include "vk/shader_module.h"

namespace halfway::render {
namespace {

struct PushConstants {
    std::uint32_t width, height;
    float gammaValue;
};

constexpr ::vk::SpecializationMapEntry kGammaEntries[] = {
    {HW_SPEC_GAMMA_TRANSFER, offsetof(GammaVariant, transfer), sizeof(std::int32_t)},
    {HW_SPEC_GAMMA_GROUP_X, offsetof(GammaVariant, groupX), sizeof(std::uint32_t)},
    {HW_SPEC_GAMMA_GROUP_Y, offsetof(GammaVariant, groupY), sizeof(std::uint32_t)},
    {HW_SPEC_GAMMA_BGRA, offsetof(GammaVariant, bgra), sizeof(VkBool32)},
};

} // namespace

GammaPass::GammaPass(const vk::Context& context, const vk::Image& linear, const vk::Buffer& codes,
                     const GammaVariant& variant, float gammaValue, const shader::Words* module)
    : variant_(variant), extent_(linear.desc.extent), gammaValue_(gammaValue) {
    using Stage = ::vk::ShaderStageFlagBits;
    sampler_ = context.device.createSampler(
        {.magFilter = ::vk::Filter::eNearest, .minFilter = ::vk::Filter::eNearest});
    // The layout comes from the one description `halfway validate` checks the module against.
    const auto bindings = layoutBindings({"gamma.comp"}, 0);
    setLayout_ = context.device.createDescriptorSetLayout(
        {.bindingCount = std::uint32_t(bindings.size()), .pBindings = bindings.data()});
    const ::vk::PushConstantRange push{
        .stageFlags = Stage::eCompute, .offset = 0, .size = sizeof(PushConstants)};
    layout_ = context.device.createPipelineLayout({.setLayoutCount = 1,
                                                   .pSetLayouts = &*setLayout_,
                                                   .pushConstantRangeCount = 1,
                                                   .pPushConstantRanges = &push});
    const ::vk::DescriptorPoolSize sizes[] = {{::vk::DescriptorType::eCombinedImageSampler, 1},
                                              {::vk::DescriptorType::eStorageBuffer, 1}};
    pool_ = context.device.createDescriptorPool(
        {.flags = ::vk::DescriptorPoolCreateFlagBits::eFreeDescriptorSet,
         .maxSets = 1,
         .poolSizeCount = 2,
         .pPoolSizes = sizes});
    set_ = context.device.allocateDescriptorSets(
        {.descriptorPool = *pool_, .descriptorSetCount = 1, .pSetLayouts = &*setLayout_});
    ::vk::DescriptorImageInfo imageInfo{.sampler = *sampler_,
                                        .imageView = *linear.view,
                                        .imageLayout = ::vk::ImageLayout::eShaderReadOnlyOptimal};
    ::vk::DescriptorBufferInfo bufferInfo{
        .buffer = *codes.buffer, .offset = 0, .range = VK_WHOLE_SIZE};
    context.device.updateDescriptorSets(
        {::vk::WriteDescriptorSet{.dstSet = *set_[0],
                                  .dstBinding = HW_BINDING_GAMMA_LINEAR,
                                  .descriptorCount = 1,
                                  .descriptorType = ::vk::DescriptorType::eCombinedImageSampler,
                                  .pImageInfo = &imageInfo},
         ::vk::WriteDescriptorSet{.dstSet = *set_[0],
                                  .dstBinding = HW_BINDING_GAMMA_CODES,
                                  .descriptorCount = 1,
                                  .descriptorType = ::vk::DescriptorType::eStorageBuffer,
                                  .pBufferInfo = &bufferInfo}},
        {});
    const auto shaderModule =
        vk::createShaderModule(context, module ? *module : vk::loadModule("gamma.comp"));
    ::vk::SpecializationInfo specialization{.mapEntryCount = std::size(kGammaEntries),
                                            .pMapEntries = kGammaEntries,
                                            .dataSize = sizeof(GammaVariant),
                                            .pData = &variant_};
    pipeline_ = context.device.createComputePipeline(
        context.pipelineCache, {.stage = {.stage = Stage::eCompute,
                                          .module = *shaderModule,
                                          .pName = "main",
                                          .pSpecializationInfo = &specialization},
                                .layout = *layout_});
}

void GammaPass::record(const ::vk::raii::CommandBuffer& cmd) const {
    cmd.bindPipeline(::vk::PipelineBindPoint::eCompute, *pipeline_);
    cmd.bindDescriptorSets(::vk::PipelineBindPoint::eCompute, *layout_, 0, *set_[0], {});
    const PushConstants push{extent_.width, extent_.height, gammaValue_};
    cmd.pushConstants<PushConstants>(*layout_, ::vk::ShaderStageFlagBits::eCompute, 0, push);
    cmd.dispatch((extent_.width + variant_.groupX - 1) / variant_.groupX,
                 (extent_.height + variant_.groupY - 1) / variant_.groupY, 1);
}

std::string GammaPass::describe() const {
    return "pass gamma: compute, transfer=" + std::to_string(variant_.transfer) + ", workgroup " +
           std::to_string(variant_.groupX) + "x" + std::to_string(variant_.groupY) +
           ", sampled image in, " + (variant_.bgra ? "BGRA8" : "RGBA8") + " storage buffer out";
}

} // namespace halfway::render
