// The frame inputs: one frame block, object buffer and descriptor set per frame in flight.
#include "render/frame_inputs.h"

#include <algorithm>

#include "render/forward_shading.h"
#include "shading.h"
#include "vk/descriptors.h"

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
        vk::DescriptorWriter()
            .writeBuffer(HW_BINDING_FRAME, ::vk::DescriptorType::eUniformBuffer, *in.frame.buffer)
            .writeBuffer(HW_BINDING_OBJECTS, ::vk::DescriptorType::eStorageBuffer,
                         *in.objects.buffer)
            .update(context.device, *in.set);
        if (shading.objectSet()) { // the specialized pipelines' lights past HW_VARYING_LIGHTS
            in.objectSet = std::move(context.device
                                         .allocateDescriptorSets({.descriptorPool = *pool_,
                                                                  .descriptorSetCount = 1,
                                                                  .pSetLayouts = &*layouts.object})
                                         .front());
            vk::DescriptorWriter()
                .writeBuffer(HW_BINDING_OBJECT, ::vk::DescriptorType::eUniformBufferDynamic,
                             *in.objects.buffer, sizeof(gpu::GpuObject))
                .update(context.device, *in.objectSet);
        }
    }
}

} // namespace halfway::render
