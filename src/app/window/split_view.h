// The window's split view (V, --split): the scene under two settings side by side, sharing the
// camera. Each half is drawn by a live renderer of its own, into its own columns only, both
// over the window renderer's scene resources (a split uploads no texture twice, and a variant
// either side compiled is kept for both); the left side's settings are the window's Controls,
// the right side's are held here.
#pragma once

#include <functional>
#include <memory>
#include <optional>

#include "app/split.h"
#include "app/window/controls.h"
#include "render/renderer.h"
#include "vk/context.h"
#include "vk/resources.h"

namespace halfway::app {

class SplitView {
  public:
    // `left`: the window's controls (their shader, uber or not, is the left half's for good).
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

    // The renderers configured for this swapchain (format UNORM, the split view's), where stale.
    void prepare(const Controls& left, ::vk::Format format, ::vk::Extent2D extent);
    // Records both halves and the divider into `target` (in vk::ImageState::Acquired), both seen
    // from `left`'s camera, and leaves it in `after`. After prepare(), once slot `slot` is free.
    void record(const ::vk::raii::CommandBuffer& cmd, const render::ColorTarget& target,
                vk::ImageState after, int slot, const Controls& left);

    std::string title(const Controls& left, double frameMs) const;
    const Controls& right() const { return right_; }
    int keysSide() const { return active(); } // the side the keys act on: 0 left, 1 right

  private:
    // One half: its renderer and, for an `srgb` side (or either in the difference view), an
    // image of its own it draws into: the swapchain is UNORM so that the other side's codes are
    // stored as written, and an sRGB side's columns are copied from there, bits as they are.
    // In the difference view each side's whole frame is read back into `codes`.
    struct Half {
        std::optional<render::LiveRenderer> renderer;
        std::optional<vk::Image> image;
        std::optional<vk::Buffer> codes;
        bool stale = true;
    };
    int active() const { return chosen_ >= 0 ? chosen_ : hovered_; }
    Columns divider(int width) const;
    void build(Half& half, const Controls& controls, ::vk::Format format, ::vk::Extent2D extent);
    // Renders both sides (`scenes`) whole, waits, and writes their heat map (with a scale bar
    // over the right half's columns) into maps_[slot]: a stall, acceptable for a view one looks
    // at.
    void drawDifference(int slot, Columns right, const scene::Scene (&scenes)[2]);

    const vk::Context& context_;
    Controls right_;
    int framesInFlight_;
    double center_ = 0.5; // the divider's middle column, as a fraction of the width
    int hovered_ = 0, chosen_ = -1;
    double lastX_ = -1;
    bool dragging_ = false;
    bool difference_ = false; // D
    int differenceMax_ = 0;
    ::vk::Format format_ = ::vk::Format::eUndefined;
    ::vk::Extent2D extent_{};
    // Nothing here is in use once destroyed: the window waits for the device first.
    Half halves_[2];
    std::vector<vk::Buffer> maps_; // per frame slot: the heat map the right half shows (D)
};

} // namespace halfway::app
