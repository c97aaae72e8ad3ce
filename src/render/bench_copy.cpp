// The yardstick copy: two buffers, one compute pipeline, timestamps around each dispatch.
#include "render/bench_copy.h"

#include <chrono>

#include "base/error.h"
#include "render/compute_pass.h"
#include "vk/commands.h"
#include "vk/resources.h"
#include "vk/shader_module.h"

namespace halfway::render {
namespace {

constexpr std::uint32_t kGroupWidth = 1024;     // bench_copy.comp's local_size_x
constexpr std::uint32_t kPixelsPerGroup = 4096; // four pixels an invocation

} // namespace

CopyTimes timeBenchCopy(const vk::Context& context, std::uint32_t pixels, int frames) {
    using Usage = ::vk::BufferUsageFlagBits;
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

    const ComputeResource resources[] = {
        {.binding = 0, .buffer = {.buffer = *source.buffer, .offset = 0, .range = VK_WHOLE_SIZE}},
        {.binding = 1,
         .buffer = {.buffer = *destination.buffer, .offset = 0, .range = VK_WHOLE_SIZE}}};
    const ComputePass pass(context, "bench_copy.comp", vk::loadModule("bench_copy.comp"),
                           resources);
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
            cmd.writeTimestamp2(::vk::PipelineStageFlagBits2::eTopOfPipe, *timestamps, 0);
            pass.dispatch(cmd, (pixels + kPixelsPerGroup - 1) / kPixelsPerGroup, 1, 1, pixels);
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

} // namespace halfway::render
