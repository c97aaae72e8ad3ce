// The window's split view (V, --split): the scene under two settings side by side, sharing the
// camera. What it draws is compose::SplitFrame's; here are the keys, the pointer and the
// divider it drags, the side the keys act on, the right side's settings (the left side's are
// the window's Controls) and the title.
#pragma once

#include <functional>
#include <memory>
#include <optional>
#include <string>

#include "app/window/window_view.h"
#include "compose/split_frame.h"
#include "vk/context.h"

namespace halfway::app {

class SplitView final : public WindowView {
  public:
    // `left`: the window's controls (their shader is the left half's for good).
    // Both halves draw over the window's scene resources (a split uploads no texture twice, and
    // a variant either side compiled is kept for both).
    SplitView(const vk::Context& context, std::shared_ptr<render::SceneResources> resources,
              const Controls& left, Controls right, int framesInFlight);

    // A key for the side the keys act on: Tab chooses the other side, D shows the difference
    // map in place of the right half, R resets both; the side's renderer takes its new settings
    // at the next frame. The returned Reaction asks the window for no rebuild of its own.
    Reaction key(const KeyPress& press, Controls& left) override;
    // Pressed on the divider, the left button drags it; the side under the cursor (the left
    // one until it enters the window) gets the keys until Tab is pressed.
    void pointer(double x, double y, ::vk::Extent2D framebuffer, bool leftButton) override;

    int sides() const override { return 2; }
    std::string sideName(int side) const override { return side == 0 ? "left" : "right"; }
    int keysSide() const override { return active(); } // 0 left, 1 right
    const Controls& side(int side, const Controls& left) const override {
        return side == 0 ? left : right_;
    }
    Reaction edit(int side, Controls& left,
                  const std::function<Reaction(Controls&)>& change) override;

    bool oneSetting() const override { return false; }
    // Both halves start as the window's settings.
    void enter(const Controls& left) override;
    // Both halves built for the window's settings at the presenter's extent, unless they are
    // already, once the scene resources' worker has compiled their pipelines (asked here, once
    // a frame until then); without waiting for the device, which uses none of them.
    void ahead(const Controls& left, const ViewFrame& frame) override;
    // The halves ready for images of this format (UNORM, the split view's) and extent.
    void prepare(const Controls& left, const ViewFrame& frame) override;
    void record(const ::vk::raii::CommandBuffer& cmd, const render::ColorTarget& target,
                vk::ImageState after, int slot, const Controls& left) override;
    std::string title(const Controls& left, double frameMs) const override;

  private:
    int active() const { return chosen_ >= 0 ? chosen_ : hovered_; }

    Controls right_;
    double center_ = 0.5; // the divider's middle column, as a fraction of the width
    int hovered_ = 0, chosen_ = -1;
    double lastX_ = -1;
    bool dragging_ = false;
    bool difference_ = false; // D
    // The revision of the window's settings ahead() built both halves for (ViewFrame::revision),
    // and the images' extent; none once a key or a widget changed a half.
    std::optional<int> aheadFor_;
    ::vk::Extent2D aheadExtent_{};
    bool entered_ = false; // V: the next prepare() starts both halves from the window's settings
    compose::SplitFrame frame_;
};

} // namespace halfway::app
