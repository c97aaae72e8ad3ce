// A 256×1 R8G8B8A8_SRGB image of codes 0..255, fetched by a compute shader into a buffer.
#include "render/decode_table.h"

#include <cstring>

#include "render/compute_pass.h"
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

    const auto sampler = context.device.createSampler(
        {.magFilter = ::vk::Filter::eNearest, .minFilter = ::vk::Filter::eNearest});
    const ComputeResource resources[] = {
        {.binding = 0,
         .image = {.sampler = *sampler,
                   .imageView = *codes.view,
                   .imageLayout = ::vk::ImageLayout::eShaderReadOnlyOptimal}},
        {.binding = 1, .buffer = {.buffer = *decoded.buffer, .offset = 0, .range = VK_WHOLE_SIZE}}};
    const ComputePass pass(context, "decode_table.comp", vk::loadModule("decode_table.comp"),
                           resources);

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
        pass.dispatch(cmd, 1, 1, 1);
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
