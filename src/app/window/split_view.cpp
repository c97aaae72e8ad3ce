// The split view's input: the keys of either side, the divider dragged, the side under the
// cursor; its frame is compose::SplitFrame's.
#include "app/window/split_view.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>

namespace halfway::app {
namespace {

constexpr double kGrab = 6; // pixels either side of the divider's middle that pick it up

compose::SideSettings settingsOf(const Controls& controls) {
    return {controls.scene(), controls.output()};
}

} // namespace

SplitView::SplitView(const vk::Context& context, std::shared_ptr<render::SceneResources> resources,
                     const Controls& left, Controls right, int framesInFlight)
    : right_(std::move(right)),
      frame_(context, std::move(resources), {left.shader(), right_.shader()}, framesInFlight) {}

Reaction SplitView::key(int key, Controls& left) {
    if (key == GLFW_KEY_TAB) {
        chosen_ = 1 - active();
        return {};
    }
    if (key == GLFW_KEY_D) {
        difference_ = !difference_;
        return {};
    }
    if (key == GLFW_KEY_R) { // the camera is shared: both sides start over
        Reaction r = left.key(key);
        right_.key(key);
        frame_.invalidate(0);
        frame_.invalidate(1);
        r.rebuild = r.swapchain = false; // the window's swapchain stays UNORM
        return r;
    }
    return edit(active(), left, [key](Controls& side) { return side.key(key); });
}

Reaction SplitView::edit(int side, Controls& left,
                         const std::function<Reaction(Controls&)>& change) {
    Reaction r = change(side == 0 ? left : right_);
    if (r.rebuild) frame_.invalidate(side);
    r.rebuild = r.swapchain = false; // the window's swapchain stays UNORM
    return r;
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

void SplitView::prepare(const Controls& left, ::vk::Format format, ::vk::Extent2D extent) {
    frame_.prepare({settingsOf(left), settingsOf(right_)},
                   difference_ ? compose::SplitMode::Difference : compose::SplitMode::Halves,
                   format, extent);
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
