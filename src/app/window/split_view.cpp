// The split view's input: the keys of either side, the divider dragged, the side under the
// cursor; its frame is compose::SplitFrame's.
#include "app/window/split_view.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace halfway::app {
namespace {

constexpr double kGrab = 6; // pixels either side of the divider's middle that pick it up

// The right side draws halfway's own shading: with a learner's shader on the left, the split
// view is the learner's against the built-in one of the same settings.
render::ShadingChoice builtIn(const Controls& controls) {
    return {controls.shader()};
}

compose::SideSettings settingsOf(const Controls& controls) {
    return {controls.scene(), controls.output()};
}

::vk::Format unormOf(::vk::Format format) {
    switch (format) {
    case ::vk::Format::eB8G8R8A8Srgb:
        return ::vk::Format::eB8G8R8A8Unorm;
    case ::vk::Format::eR8G8B8A8Srgb:
        return ::vk::Format::eR8G8B8A8Unorm;
    default:
        return format;
    }
}

} // namespace

SplitView::SplitView(const vk::Context& context, std::shared_ptr<render::SceneResources> resources,
                     const Controls& left, Controls right, int framesInFlight)
    : right_(std::move(right)),
      frame_(context, std::move(resources), {left.shading(), builtIn(right_)}, framesInFlight) {
    right_.setFile(nullptr);
}

Reaction SplitView::key(const KeyPress& press, Controls& left) {
    if (press.action == KeyAction::OtherHalf) {
        chosen_ = 1 - active();
        return {};
    }
    if (press.action == KeyAction::Difference) {
        difference_ = !difference_;
        return {};
    }
    if (press.action == KeyAction::Reset) { // the camera is shared: both sides start over
        left.apply(press);
        right_.apply(press);
        frame_.invalidate(0);
        frame_.invalidate(1);
        return {}; // the window's swapchain stays UNORM
    }
    return edit(active(), left, [press](Controls& side) { return side.apply(press); });
}

Reaction SplitView::edit(int side, Controls& left,
                         const std::function<Reaction(Controls&)>& change) {
    const Reaction r = change(side == 0 ? left : right_);
    if (r.rebuild) frame_.invalidate(side);
    return {}; // the window's swapchain stays UNORM
}

void SplitView::enter(const Controls& /*left*/) {
    chosen_ = -1;
    difference_ = false;
    entered_ = true;
}

void SplitView::pointer(double x, double y, ::vk::Extent2D framebuffer, bool leftButton) {
    const double width = framebuffer.width, middle = std::floor(center_ * width);
    if (leftButton && (dragging_ || std::abs(x - middle) <= kGrab)) {
        dragging_ = true;
        center_ = std::clamp(x / std::max(width, 1.0), 0.0, 1.0);
    } else {
        dragging_ = false;
    }
    if (x < 0 || y < 0 || x >= width || y >= framebuffer.height) return; // not over the window
    if (x != lastX_) chosen_ = -1; // a moved cursor chooses again
    lastX_ = x;
    hovered_ = x < middle ? 0 : 1;
}

void SplitView::ahead(const Controls& left, const ViewFrame& frame) {
    if (aheadFor_ == frame.revision && aheadExtent_ == frame.extent) return;
    Controls right = left;
    right.setFile(nullptr);
    // The split view's images are UNORM whatever the window's encoding.
    const std::array<compose::SideSettings, 2> sides = {settingsOf(left), settingsOf(right)};
    // Compiled by the worker first: beside a learner's shader, the built-in side's pipelines
    // are new, and a compile here would fall in the frame (33-50 ms frames, measured).
    if (!frame_.request(sides, unormOf(frame.format), frame.extent)) return;
    right_ = std::move(right);
    frame_.invalidate(0);
    frame_.invalidate(1);
    frame_.prepare(sides, compose::SplitMode::Halves, unormOf(frame.format), frame.extent);
    aheadFor_ = frame.revision;
    aheadExtent_ = frame.extent;
}

void SplitView::prepare(const Controls& left, const ViewFrame& frame) {
    // Entered with V: both halves as the window was, built ahead for it unless it changed since.
    if (entered_ && (aheadFor_ != frame.revision || aheadExtent_ != frame.extent)) {
        right_ = left;
        right_.setFile(nullptr);
        frame_.invalidate(0);
        frame_.invalidate(1);
    }
    entered_ = false;
    aheadFor_.reset();
    frame_.setShading(0, left.shading()); // the learner's shader, saved again
    frame_.prepare({settingsOf(left), settingsOf(right_)},
                   difference_ ? compose::SplitMode::Difference : compose::SplitMode::Halves,
                   frame.format, frame.extent);
}

void SplitView::record(const ::vk::raii::CommandBuffer& cmd, const render::ColorTarget& target,
                       vk::ImageState after, int slot, const Controls& left) {
    // The camera is shared: the right side is seen from the left side's.
    std::array<scene::Scene, 2> scenes = {left.scene(), right_.scene()};
    scenes[1].camera = scenes[0].camera;
    const int width = int(frame_.extent().width);
    frame_.record(cmd, target, after, slot, scenes,
                  compose::dividerColumns(width, int(std::floor(center_ * width))));
}

std::string SplitView::title(const Controls& left, double frameMs) const {
    const int side = active();
    char ms[32];
    std::snprintf(ms, sizeof ms, " | %.2f ms", frameMs);
    const std::string right = difference_ ? " (showing |left - right|, max " +
                                                std::to_string(frame_.differenceMax()) + " codes)"
                                          : "";
    return std::string("halfway - ") + (side == 0 ? "*" : "") + "left: " + left.describe() +
           " || " + (side == 1 ? "*" : "") + "right: " + right_.describe() + right + ms;
}

} // namespace halfway::app
