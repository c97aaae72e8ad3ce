// The probe's pixel of each frame, copied into a host-visible buffer.
#include "render/pixel_readback.h"

#include <stdexcept>

namespace halfway::render {

PixelReadback::PixelReadback(const vk::Context& context, int slots)
    : buffer_(vk::createBuffer(context, ::vk::DeviceSize(slots) * 4,
                               ::vk::BufferUsageFlagBits::eTransferDst, vk::MemoryUse::Readback)),
      recorded_(std::size_t(slots)) {}

void PixelReadback::record(const ::vk::raii::CommandBuffer& cmd, int slot, ::vk::Image image,
                           ::vk::Format format, int x, int y, vk::ImageState before,
                           vk::ImageState after) {
    if (vk::bytesPerTexel(format) != 4)
        throw std::logic_error("pixel readback: the copy needs a 4-byte format");
    if (before != vk::ImageState::TransferSrc)
        vk::imageBarrier(cmd, image, before, vk::ImageState::TransferSrc);
    // A copy, not a blit: a blit would decode an sRGB image's codes.
    cmd.copyImageToBuffer(
        image, ::vk::ImageLayout::eTransferSrcOptimal, *buffer_.buffer,
        ::vk::BufferImageCopy{
            .bufferOffset = ::vk::DeviceSize(slot) * 4,
            .imageSubresource = {.aspectMask = ::vk::ImageAspectFlagBits::eColor, .layerCount = 1},
            .imageOffset = {x, y, 0},
            .imageExtent = {1, 1, 1}});
    vk::memoryBarrier(cmd, vk::MemoryState::TransferWrite, vk::MemoryState::HostRead);
    if (after != vk::ImageState::TransferSrc)
        vk::imageBarrier(cmd, image, vk::ImageState::TransferSrc, after);
    recorded_.at(std::size_t(slot)) = vk::isBgra(format);
}

std::optional<std::array<std::uint8_t, 4>> PixelReadback::read(int slot) const {
    const std::optional<bool> bgra = recorded_.at(std::size_t(slot));
    if (!bgra) return std::nullopt;
    const auto* bytes = static_cast<const std::uint8_t*>(buffer_.mapped) + std::size_t(slot) * 4;
    if (*bgra) return std::array{bytes[2], bytes[1], bytes[0], bytes[3]};
    return std::array{bytes[0], bytes[1], bytes[2], bytes[3]};
}

} // namespace halfway::render
