// The window's split view (V, --split): the scene under two settings side by side, sharing the
// camera. What it draws is compose::SplitFrame's; here are the keys, the pointer and the
// divider it drags, the side the keys act on, the right side's settings (the left side's are
// the window's Controls) and the title.
#pragma once

#include <functional>
#include <memory>
#include <string>

#include "app/window/controls.h"
#include "compose/split_frame.h"
#include "render/frame_targets.h"
#include "vk/context.h"

namespace halfway::app {

class SplitView {
  public:
    // `left`: the window's controls (their shader is the left half's for good).
    // Both halves draw over the window renderer's scene resources (a split uploads no texture
    // twice, and a variant either side compiled is kept for both).
    SplitView(const vk::Context& context, std::shared_ptr<render::SceneResources> resources,
              const Controls& left, Controls right, int framesInFlight);

    // A key for the side the keys act on (`left` is the window's controls): Tab chooses the
    // other side, D shows the difference map in place of the right half, R resets both; the side's
    // renderer takes its new settings at the next frame. The returned Reaction asks the window
    // for no rebuild of its own.
    Reaction key(int glfwKey, Controls& left);
    // A panel widget's change of one side's settings (0: `left`, the window's controls; 1: the
    // right side's), taken as key() takes a key's.
    Reaction edit(int side, Controls& left, const std::function<Reaction(Controls&)>& change);
    // The cursor in framebuffer pixels and the left button: pressed on the divider it drags
    // it; the side under the cursor (the left one until it enters the window) gets the keys
    // until Tab is pressed.
    void pointer(double x, double y, ::vk::Extent2D framebuffer, bool leftButton);

    // The halves ready for images of this format (UNORM, the split view's) and extent.
    void prepare(const Controls& left, ::vk::Format format, ::vk::Extent2D extent);
    // Records both halves and the divider into `target` (in vk::ImageState::Acquired), both seen
    // from `left`'s camera, and leaves it in `after`. After prepare(), once slot `slot` is free.
    void record(const ::vk::raii::CommandBuffer& cmd, const render::ColorTarget& target,
                vk::ImageState after, int slot, const Controls& left);

    std::string title(const Controls& left, double frameMs) const;
    const Controls& right() const { return right_; }
    int keysSide() const { return active(); } // the side the keys act on: 0 left, 1 right

  private:
    int active() const { return chosen_ >= 0 ? chosen_ : hovered_; }

    Controls right_;
    double center_ = 0.5; // the divider's middle column, as a fraction of the width
    int hovered_ = 0, chosen_ = -1;
    double lastX_ = -1;
    bool dragging_ = false;
    bool difference_ = false; // D
    compose::SplitFrame frame_;
};

} // namespace halfway::app
