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
    const auto objectBindings = shading.objectBindings();
    const ::vk::DescriptorPoolSize poolSizes[] = {
        {::vk::DescriptorType::eUniformBuffer, count},
        {::vk::DescriptorType::eStorageBuffer, count},
        {::vk::DescriptorType::eUniformBufferDynamic,
         count * std::uint32_t(std::max<std::size_t>(objectBindings.size(), 1))}};
    const std::size_t objects = std::max<std::size_t>(objectCount, 1);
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
                 .objects = vk::createBuffer(context, shading.objectBlockSize() * objects,
                                             ::vk::BufferUsageFlagBits::eStorageBuffer |
                                                 ::vk::BufferUsageFlagBits::eUniformBuffer,
                                             vk::MemoryUse::Upload)});
        if (shading.vertexStride() > 0)
            in.vertices = vk::createBuffer(
                context, std::size_t(shading.vertexStride()) * HW_MAX_POLYGON * objects,
                ::vk::BufferUsageFlagBits::eVertexBuffer, vk::MemoryUse::Upload);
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
        // The specialized pipelines' lights past HW_VARYING_LIGHTS, a learner's uniform blocks.
        if (shading.objectSet()) {
            in.objectSet = std::move(context.device
                                         .allocateDescriptorSets({.descriptorPool = *pool_,
                                                                  .descriptorSetCount = 1,
                                                                  .pSetLayouts = &*layouts.object})
                                         .front());
            vk::DescriptorWriter writer;
            for (const ForwardShading::ObjectBinding& b : objectBindings)
                writer.writeBuffer(b.binding, ::vk::DescriptorType::eUniformBufferDynamic,
                                   *in.objects.buffer, b.size, b.offset);
            writer.update(context.device, *in.objectSet);
        }
    }
}

} // namespace halfway::render
