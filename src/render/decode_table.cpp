// A 256×1 R8G8B8A8_SRGB image of codes 0..255, fetched by a compute shader into a buffer.
#include "render/decode_table.h"

#include <cstring>

#include "render/pipeline_interface.h"
#include "vk/commands.h"
#include "vk/resources.h"
#include "vk/shader_module.h"

namespace halfway::render {

std::array<double, 256> readSrgbDecodeTable(const vk::Context& context) {
    using Usage = ::vk::ImageUsageFlagBits;
    vk::Image codes = vk::createImage(context, {.format = ::vk::Format::eR8G8B8A8Srgb,
                                                .extent = {256, 1},
                                                .usage = Usage::eSampled | Usage::eTransferDst});
    vk::Buffer staging = vk::createBuffer(context, 256 * 4, ::vk::BufferUsageFlagBits::eTransferSrc,
                                          vk::MemoryUse::Upload);
    auto* texels = static_cast<std::uint8_t*>(staging.mapped);
    for (int c = 0; c < 256; ++c)
        for (int k = 0; k < 4; ++k)
            texels[c * 4 + k] = std::uint8_t(c);
    vk::Buffer decoded =
        vk::createBuffer(context, 256 * sizeof(float), ::vk::BufferUsageFlagBits::eStorageBuffer,
                         vk::MemoryUse::Readback);

    auto sampler = context.device.createSampler(
        {.magFilter = ::vk::Filter::eNearest, .minFilter = ::vk::Filter::eNearest});
    const auto bindings = render::layoutBindings({"decode_table.comp"}, 0);
    auto setLayout = context.device.createDescriptorSetLayout(
        {.bindingCount = std::uint32_t(bindings.size()), .pBindings = bindings.data()});
    auto layout =
        context.device.createPipelineLayout({.setLayoutCount = 1, .pSetLayouts = &*setLayout});
    const ::vk::DescriptorPoolSize sizes[] = {{::vk::DescriptorType::eCombinedImageSampler, 1},
                                              {::vk::DescriptorType::eStorageBuffer, 1}};
    auto pool = context.device.createDescriptorPool(
        {.flags = ::vk::DescriptorPoolCreateFlagBits::eFreeDescriptorSet,
         .maxSets = 1,
         .poolSizeCount = 2,
         .pPoolSizes = sizes});
    auto sets = context.device.allocateDescriptorSets(
        {.descriptorPool = *pool, .descriptorSetCount = 1, .pSetLayouts = &*setLayout});
    ::vk::DescriptorImageInfo imageInfo{.sampler = *sampler,
                                        .imageView = *codes.view,
                                        .imageLayout = ::vk::ImageLayout::eShaderReadOnlyOptimal};
    ::vk::DescriptorBufferInfo bufferInfo{
        .buffer = *decoded.buffer, .offset = 0, .range = VK_WHOLE_SIZE};
    context.device.updateDescriptorSets(
        {::vk::WriteDescriptorSet{.dstSet = *sets[0],
                                  .dstBinding = 0,
                                  .descriptorCount = 1,
                                  .descriptorType = ::vk::DescriptorType::eCombinedImageSampler,
                                  .pImageInfo = &imageInfo},
         ::vk::WriteDescriptorSet{.dstSet = *sets[0],
                                  .dstBinding = 1,
                                  .descriptorCount = 1,
                                  .descriptorType = ::vk::DescriptorType::eStorageBuffer,
                                  .pBufferInfo = &bufferInfo}},
        {});
    auto module = vk::createShaderModule(context, vk::loadModule("decode_table.comp"));
    auto pipeline = context.device.createComputePipeline(
        context.pipelineCache, {.stage = {.stage = ::vk::ShaderStageFlagBits::eCompute,
                                          .module = *module,
                                          .pName = "main"},
                                .layout = *layout});

    vk::submitAndWait(context, [&](const ::vk::raii::CommandBuffer& cmd) {
        vk::imageBarrier(cmd, *codes.image, vk::ImageState::Undefined, vk::ImageState::TransferDst);
        ::vk::BufferImageCopy region{
            .imageSubresource = {.aspectMask = ::vk::ImageAspectFlagBits::eColor,
                                 .mipLevel = 0,
                                 .baseArrayLayer = 0,
                                 .layerCount = 1},
            .imageExtent = {256, 1, 1}};
        cmd.copyBufferToImage(*staging.buffer, *codes.image, ::vk::ImageLayout::eTransferDstOptimal,
                              region);
        vk::imageBarrier(cmd, *codes.image, vk::ImageState::TransferDst,
                         vk::ImageState::ComputeSampled);
        cmd.bindPipeline(::vk::PipelineBindPoint::eCompute, *pipeline);
        cmd.bindDescriptorSets(::vk::PipelineBindPoint::eCompute, *layout, 0, *sets[0], {});
        cmd.dispatch(1, 1, 1);
        vk::memoryBarrier(cmd, vk::MemoryState::ComputeWrite, vk::MemoryState::HostRead);
    });
    std::array<float, 256> values{};
    std::memcpy(values.data(), decoded.mapped, sizeof(values));
    std::array<double, 256> table{};
    for (int c = 0; c < 256; ++c)
        table[c] = values[c];
    return table;
}

} // namespace halfway::render
