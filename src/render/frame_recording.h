// One frame recorded into a command buffer: the forward pass, compute's gamma pass and the
// delivery of its results (readback copies, or a caller's image), with timestamps between them.
#pragma once

#include <cstdint>
#include <variant>

#include "render/forward_pass.h"
#include "render/frame_inputs.h"
#include "render/frame_targets.h"
#include "vk/commands.h"
#include "vk/context.h"
#include "vk/resources.h"

namespace halfway::render {

// Timestamp slots: the frame's first, after the scene pass, after the gamma pass (compute
// only), after the readback copies.
enum Stamp : std::uint32_t { kStampStart, kStampScene, kStampGamma, kStampReadback, kStampCount };

// How a queue's timestamps count: only the low timestampValidBits of a stamp are written, so the
// counter wraps there, and a tick lasts timestampPeriod nanoseconds.
struct StampClock {
    std::uint64_t mask = 0; // the valid bits; 0: the queue writes no timestamps
    double msPerTick = 0;
    // The milliseconds from stamp `from` to the later stamp `to`, across a wrap between them.
    double ms(std::uint64_t from, std::uint64_t to) const {
        return double((to - from) & mask) * msPerTick;
    }
};
// The clock of `context`'s queue.
StampClock stampClock(const vk::Context& context);

// A caller's image as one frame ends in it (CallerImage): drawn, or compute's codes copied in,
// from its `before` state, and left in `after`.
struct CallerFrame {
    const ColorTarget& target;
    vk::ImageState after;
};
// Where one recorded frame ends, as its targets' destination says.
using FrameEnd = std::variant<OwnImage, CallerFrame>;

// Where a frame writes its timestamps: kStampCount queries of `pool` from `first`; no pool: none.
struct FrameStamps {
    const ::vk::raii::QueryPool* pool = nullptr;
    std::uint32_t first = 0;
    // Where the frame copies its stamps (at byte first * 8), so that they are read from memory:
    // lavapipe's vkGetQueryPoolResults waits for the whole device, the next frame included.
    const vk::Buffer* copies = nullptr;
};

// One frame: the forward pass, compute's gamma pass, and the results where `end` says (the
// targets' destination); the timestamps of Stamp where `stamps` says.
void recordFrame(const ::vk::raii::CommandBuffer& cmd, const FrameTargets& t,
                 const ForwardPass& pass, const FrameInputs& inputs, int slot, const FrameEnd& end,
                 const FrameStamps& stamps);

} // namespace halfway::render
