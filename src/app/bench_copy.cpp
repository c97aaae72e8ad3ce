// The yardstick copy: two buffers, one compute pipeline, timestamps around each dispatch.
#include "app/bench_copy.h"

#include <chrono>

#include "base/error.h"
#include "vk/commands.h"
#include "vk/resources.h"
#include "vk/shader_module.h"

namespace halfway::app {
namespace {

constexpr std::uint32_t kGroupWidth = 1024;     // bench_copy.comp's local_size_x
constexpr std::uint32_t kPixelsPerGroup = 4096; // four pixels an invocation

} // namespace

CopyTimes timeBenchCopy(const vk::Context& context, std::uint32_t pixels, int frames) {
    using Usage = ::vk::BufferUsageFlagBits;
    using Stage = ::vk::ShaderStageFlagBits;
    const auto& limits = context.properties.limits;
    if (limits.maxComputeWorkGroupInvocations < kGroupWidth ||
        limits.maxComputeWorkGroupSize[0] < kGroupWidth)
        throwDevice(std::string(context.properties.deviceName.data()) +
                    " has no 1024-wide compute groups (bench yardstick)");
    // The source lives in device memory as the gamma pass's intermediate does; the destination
    // is host-visible as the gamma pass's codes are, so both write to the same kind of memory.
    vk::Buffer source =
        vk::createBuffer(context, ::vk::DeviceSize(pixels) * 8,
                         Usage::eStorageBuffer | Usage::eTransferDst, vk::MemoryUse::Device);
    vk::Buffer destination = vk::createBuffer(context, ::vk::DeviceSize(pixels) * 4,
                                              Usage::eStorageBuffer, vk::MemoryUse::Readback);

    const ::vk::DescriptorSetLayoutBinding bindings[] = {
        {.binding = 0,
         .descriptorType = ::vk::DescriptorType::eStorageBuffer,
         .descriptorCount = 1,
         .stageFlags = Stage::eCompute},
        {.binding = 1,
         .descriptorType = ::vk::DescriptorType::eStorageBuffer,
         .descriptorCount = 1,
         .stageFlags = Stage::eCompute}};
    auto setLayout =
        context.device.createDescriptorSetLayout({.bindingCount = 2, .pBindings = bindings});
    const ::vk::PushConstantRange push{
        .stageFlags = Stage::eCompute, .offset = 0, .size = sizeof(std::uint32_t)};
    auto layout = context.device.createPipelineLayout({.setLayoutCount = 1,
                                                       .pSetLayouts = &*setLayout,
                                                       .pushConstantRangeCount = 1,
                                                       .pPushConstantRanges = &push});
    const ::vk::DescriptorPoolSize size{::vk::DescriptorType::eStorageBuffer, 2};
    auto pool = context.device.createDescriptorPool(
        {.flags = ::vk::DescriptorPoolCreateFlagBits::eFreeDescriptorSet,
         .maxSets = 1,
         .poolSizeCount = 1,
         .pPoolSizes = &size});
    auto sets = context.device.allocateDescriptorSets(
        {.descriptorPool = *pool, .descriptorSetCount = 1, .pSetLayouts = &*setLayout});
    const ::vk::DescriptorBufferInfo infos[] = {
        {.buffer = *source.buffer, .offset = 0, .range = VK_WHOLE_SIZE},
        {.buffer = *destination.buffer, .offset = 0, .range = VK_WHOLE_SIZE}};
    context.device.updateDescriptorSets(
        {::vk::WriteDescriptorSet{.dstSet = *sets[0],
                                  .dstBinding = 0,
                                  .descriptorCount = 1,
                                  .descriptorType = ::vk::DescriptorType::eStorageBuffer,
                                  .pBufferInfo = &infos[0]},
         ::vk::WriteDescriptorSet{.dstSet = *sets[0],
                                  .dstBinding = 1,
                                  .descriptorCount = 1,
                                  .descriptorType = ::vk::DescriptorType::eStorageBuffer,
                                  .pBufferInfo = &infos[1]}},
        {});
    auto module = vk::createShaderModule(context, vk::loadModule("bench_copy.comp"));
    auto pipeline = context.device.createComputePipeline(
        context.pipelineCache,
        {.stage = {.stage = Stage::eCompute, .module = *module, .pName = "main"},
         .layout = *layout});
    auto timestamps =
        context.device.createQueryPool({.queryType = ::vk::QueryType::eTimestamp, .queryCount = 2});

    // Defined contents, so the copy reads what a real intermediate would hold, not garbage.
    vk::submitAndWait(context, [&](const ::vk::raii::CommandBuffer& cmd) {
        cmd.fillBuffer(*source.buffer, 0, VK_WHOLE_SIZE, 0x3c003c00u); // rgba16f (1, 1, ...)
        vk::memoryBarrier(cmd, vk::MemoryState::TransferWrite, vk::MemoryState::ComputeRead);
    });
    const double period = limits.timestampPeriod * 1e-6; // ns → ms
    CopyTimes times;
    for (int frame = 0; frame <= frames; ++frame) {
        const auto start = std::chrono::steady_clock::now();
        vk::submitAndWait(context, [&](const ::vk::raii::CommandBuffer& cmd) {
            cmd.resetQueryPool(*timestamps, 0, 2);
            cmd.bindPipeline(::vk::PipelineBindPoint::eCompute, *pipeline);
            cmd.bindDescriptorSets(::vk::PipelineBindPoint::eCompute, *layout, 0, *sets[0], {});
            cmd.pushConstants<std::uint32_t>(*layout, Stage::eCompute, 0, pixels);
            cmd.writeTimestamp2(::vk::PipelineStageFlagBits2::eTopOfPipe, *timestamps, 0);
            cmd.dispatch((pixels + kPixelsPerGroup - 1) / kPixelsPerGroup, 1, 1);
            cmd.writeTimestamp2(::vk::PipelineStageFlagBits2::eComputeShader, *timestamps, 1);
            vk::memoryBarrier(cmd, vk::MemoryState::ComputeWrite, vk::MemoryState::HostRead);
        });
        const std::chrono::duration<double, std::milli> wall =
            std::chrono::steady_clock::now() - start;
        auto [result, stamps] = timestamps.getResults<std::uint64_t>(
            0, 2, 2 * sizeof(std::uint64_t), sizeof(std::uint64_t),
            ::vk::QueryResultFlagBits::e64 | ::vk::QueryResultFlagBits::eWait);
        if (frame == 0) continue; // warm-up
        times.gpu.push_back(double(stamps[1] - stamps[0]) * period);
        times.wall.push_back(wall.count());
    }
    return times;
}

} // namespace halfway::app
