// The frame inputs: one frame block, object buffer and descriptor set per frame in flight.
#include "render/frame_inputs.h"

#include <algorithm>

#include "render/forward_shading.h"
#include "shading.h"

namespace halfway::render {

FrameInputs::FrameInputs(const vk::Context& context, const ForwardLayouts& layouts,
                         std::size_t objectCount, const ForwardShading& shading, int slots) {
    const auto count = std::uint32_t(std::max(slots, 1));
    const ::vk::DescriptorPoolSize poolSizes[] = {
        {::vk::DescriptorType::eUniformBuffer, count},
        {::vk::DescriptorType::eStorageBuffer, count},
        {::vk::DescriptorType::eUniformBufferDynamic, count}};
    pool_ = context.device.createDescriptorPool(
        {.flags = ::vk::DescriptorPoolCreateFlagBits::eFreeDescriptorSet,
         .maxSets = 2 * count,
         .poolSizeCount = 3,
         .pPoolSizes = poolSizes});
    std::vector<::vk::WriteDescriptorSet> writes;
    std::vector<::vk::DescriptorBufferInfo> bufferInfos(3 * count);
    for (std::uint32_t i = 0; i < count; ++i) {
        Slot& in = slots_.emplace_back(
            Slot{.frame = vk::createBuffer(context, shading.frameBlockSize(),
                                           ::vk::BufferUsageFlagBits::eUniformBuffer,
                                           vk::MemoryUse::Upload),
                 .objects = vk::createBuffer(
                     context, sizeof(gpu::GpuObject) * std::max<std::size_t>(objectCount, 1),
                     ::vk::BufferUsageFlagBits::eStorageBuffer |
                         ::vk::BufferUsageFlagBits::eUniformBuffer,
                     vk::MemoryUse::Upload)});
        in.set = std::move(context.device
                               .allocateDescriptorSets({.descriptorPool = *pool_,
                                                        .descriptorSetCount = 1,
                                                        .pSetLayouts = &*layouts.frame})
                               .front());
        bufferInfos[3 * i] = ::vk::DescriptorBufferInfo{
            .buffer = *in.frame.buffer, .offset = 0, .range = VK_WHOLE_SIZE};
        bufferInfos[3 * i + 1] = ::vk::DescriptorBufferInfo{
            .buffer = *in.objects.buffer, .offset = 0, .range = VK_WHOLE_SIZE};
        bufferInfos[3 * i + 2] = ::vk::DescriptorBufferInfo{
            .buffer = *in.objects.buffer, .offset = 0, .range = sizeof(gpu::GpuObject)};
        writes.push_back({.dstSet = *in.set,
                          .dstBinding = HW_BINDING_FRAME,
                          .descriptorCount = 1,
                          .descriptorType = ::vk::DescriptorType::eUniformBuffer,
                          .pBufferInfo = &bufferInfos[3 * i]});
        writes.push_back({.dstSet = *in.set,
                          .dstBinding = HW_BINDING_OBJECTS,
                          .descriptorCount = 1,
                          .descriptorType = ::vk::DescriptorType::eStorageBuffer,
                          .pBufferInfo = &bufferInfos[3 * i + 1]});
        if (shading.objectSet()) { // the specialized pipelines' lights past HW_VARYING_LIGHTS
            in.objectSet = std::move(context.device
                                         .allocateDescriptorSets({.descriptorPool = *pool_,
                                                                  .descriptorSetCount = 1,
                                                                  .pSetLayouts = &*layouts.object})
                                         .front());
            writes.push_back({.dstSet = *in.objectSet,
                              .dstBinding = HW_BINDING_OBJECT,
                              .descriptorCount = 1,
                              .descriptorType = ::vk::DescriptorType::eUniformBufferDynamic,
                              .pBufferInfo = &bufferInfos[3 * i + 2]});
        }
    }
    context.device.updateDescriptorSets(writes, {});
}

} // namespace halfway::render
