// One pixel of each frame copied into host memory, a buffer slot per frame in flight, read once
// that slot's fence has signalled: the window's probe shows the code drawn at its pixel without
// a frame waiting for the device.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <vector>

#include "vk/commands.h"
#include "vk/context.h"
#include "vk/resources.h"

namespace halfway::render {

class PixelReadback {
  public:
    PixelReadback(const vk::Context& context, int slots);

    // Copies pixel (x, y) of `image` (a 4-byte colour format) into slot `slot`: the stored
    // bytes, whatever the format's encoding, so an sRGB image gives its codes. The image goes
    // from `before` to TransferSrc for the copy, then to `after`.
    void record(const ::vk::raii::CommandBuffer& cmd, int slot, ::vk::Image image,
                ::vk::Format format, int x, int y, vk::ImageState before, vk::ImageState after);
    // The R, G, B, A codes slot `slot`'s last record() copied, once the caller knows the device
    // is done with its frame; none before its first. Reads host memory only.
    std::optional<std::array<std::uint8_t, 4>> read(int slot) const;

  private:
    vk::Buffer buffer_;                         // 4 bytes a slot, host-visible and mapped
    std::vector<std::optional<bool>> recorded_; // per slot: copied, from a B, G, R, A image
};

} // namespace halfway::render
