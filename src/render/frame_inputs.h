// What a frame rewrites: per frame in flight, the frame block, the per-object data, their
// descriptor set and the draw list. The camera lives here, so moving it rebuilds nothing.
#pragma once

#include <optional>
#include <vector>

#include "render/forward_pass.h"
#include "vk/resources.h"

namespace halfway::render {

class FrameInputs {
  public:
    // One slot per frame in flight, sized for `objectCount` objects; `layouts` (the shading's)
    // gives the frame set's layout, `shading` the frame block's size and whether there is an
    // object set.
    FrameInputs(const vk::Context& context, const ForwardLayouts& layouts, std::size_t objectCount,
                const ForwardShading& shading, int slots);

    // Host-written, device-read: the caller rewrites a slot only once the device is done with it.
    struct Slot {
        vk::Buffer frame;                   // the shading's frame block
        vk::Buffer objects;                 // each object's share (ForwardShading::objectBlockSize)
        std::optional<vk::Buffer> vertices; // HW_MAX_POLYGON per object, where the shading has
        ::vk::raii::DescriptorSet set{nullptr};
        ::vk::raii::DescriptorSet objectSet{nullptr}; // `objects` as a dynamic uniform block
        std::vector<ForwardDraw> draws;
    };
    Slot& slot(int index) { return slots_[std::size_t(index)]; }
    const Slot& slot(int index) const { return slots_[std::size_t(index)]; }
    int slots() const { return int(slots_.size()); }

  private:
    // Members in creation order; destruction runs bottom-up.
    ::vk::raii::DescriptorPool pool_{nullptr};
    std::vector<Slot> slots_;
};

} // namespace halfway::render
