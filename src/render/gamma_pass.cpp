// Gamma pass set-up: one sampled image in, one storage buffer out, specialized pipeline.
#include "render/gamma_pass.h"

#include <cstddef>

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

ComputePass createPass(const vk::Context& context, const ::vk::raii::Sampler& sampler,
                       const vk::Image& linear, const vk::Buffer& codes,
                       const GammaVariant& variant, const shader::Words& module) {
    const ComputeResource resources[] = {
        {.binding = HW_BINDING_GAMMA_LINEAR,
         .image = {.sampler = *sampler,
                   .imageView = *linear.view,
                   .imageLayout = ::vk::ImageLayout::eShaderReadOnlyOptimal}},
        {.binding = HW_BINDING_GAMMA_CODES,
         .buffer = {.buffer = *codes.buffer, .offset = 0, .range = VK_WHOLE_SIZE}}};
    const ::vk::SpecializationInfo specialization{.mapEntryCount = std::size(kGammaEntries),
                                                  .pMapEntries = kGammaEntries,
                                                  .dataSize = sizeof(GammaVariant),
                                                  .pData = &variant};
    return ComputePass(context, "gamma.comp", module, resources,
                       &specialization);
}

} // namespace

GammaPass::GammaPass(const vk::Context& context, const vk::Image& linear, const vk::Buffer& codes,
                     const GammaVariant& variant, float gammaValue, const shader::Words* module)
    : sampler_(context.device.createSampler(
          {.magFilter = ::vk::Filter::eNearest, .minFilter = ::vk::Filter::eNearest})),
      pass_(createPass(context, sampler_, linear, codes, variant,
                       module ? *module : vk::loadModule("gamma.comp"))),
      variant_(variant), extent_(linear.desc.extent), gammaValue_(gammaValue) {}

void GammaPass::record(const ::vk::raii::CommandBuffer& cmd) const {
    pass_.dispatch(cmd, (extent_.width + variant_.groupX - 1) / variant_.groupX,
                   (extent_.height + variant_.groupY - 1) / variant_.groupY, 1,
                   PushConstants{extent_.width, extent_.height, gammaValue_});
}

std::string GammaPass::describe() const {
    return "pass gamma: compute, transfer=" + std::to_string(variant_.transfer) + ", workgroup " +
           std::to_string(variant_.groupX) + "x" + std::to_string(variant_.groupY) +
           ", sampled image in, " + (variant_.bgra ? "BGRA8" : "RGBA8") + " storage buffer out";
}

} // namespace halfway::render
