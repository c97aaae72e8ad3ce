// How the window draws its frame: one interface, a class per view (the single view, the split
// view), the frame loop calling it the same way whichever is shown; V swaps the two.
#pragma once

#include <functional>
#include <optional>
#include <string>

#include "app/window/controls.h"
#include "app/window/keys.h"
#include "image/image.h"
#include "render/frame_targets.h"
#include "render/live_renderer.h"
#include "vk/commands.h"

namespace halfway::app {

// What one frame asks of the view, beyond the controls' settings.
struct ViewFrame {
    int number = 0;
    // The presenter's images: their format and extent, whether each has a view in the other
    // encoding, and whether they changed this frame (a new size or encoding).
    ::vk::Format format = ::vk::Format::eUndefined;
    ::vk::Extent2D extent{};
    bool eitherEncoding = false;
    bool imagesNew = false;
    bool rebuild = false; // the settings changed this frame (a key, a widget)
    int revision = 0;     // how many frames changed the settings so far
    bool shot = false;    // the frame is copied out: it draws the settings asked for
    bool linear = false;  // and keeps their radiance (the screenshot's EXR)
};

// What a view reports: --verbose's lines, and those the panel's log shows too.
struct ViewLog {
    std::function<void(const std::string&)> verbose, panel;
};

class WindowView {
  public:
    virtual ~WindowView() = default;

    // A settings key or the view's own (keys.h), for the side the keys act on; `controls` are
    // the window's. The loop takes the window's keys (V, P, F1, H, Esc) before.
    virtual Reaction key(const KeyPress& press, Controls& controls) = 0;
    // The pointer in framebuffer pixels and the left button, while the panel does not want them.
    virtual void pointer(double /*x*/, double /*y*/, ::vk::Extent2D /*framebuffer*/,
                         bool /*leftButton*/) {}

    // The sides the panel shows a tab each for (one: the window's controls alone), their names,
    // the one the keys act on, and a widget's change of one, taken as a key's.
    virtual int sides() const { return 1; }
    virtual std::string sideName(int /*side*/) const { return {}; }
    virtual int keysSide() const { return 0; }
    virtual const Controls& side(int /*side*/, const Controls& controls) const { return controls; }
    virtual Reaction edit(int /*side*/, Controls& controls,
                          const std::function<Reaction(Controls&)>& change) {
        return change(controls);
    }

    // Whether the frame shows the window's settings alone: the swapchain follows their encoding,
    // the probe reads the frame, and a screenshot has their radiance as EXR. Otherwise the
    // images are UNORM and screenshots are PNG only.
    virtual bool oneSetting() const = 0;
    // V shows this view from now on, starting from the window's settings.
    virtual void enter(const Controls& /*controls*/) {}
    // While another view is shown and the settings have stayed the same a while: builds what
    // showing this one would need, so that V does not build it in its frame.
    virtual void ahead(const Controls& /*controls*/, const ViewFrame& /*frame*/) {}

    // Ready to record the controls' settings into the presenter's images (`frame`'s).
    virtual void prepare(const Controls& controls, const ViewFrame& frame) = 0;
    // Records the frame into `target` (in vk::ImageState::Acquired), seen from `controls`'
    // camera, and leaves it in `after`. After prepare(), once slot `slot` is free.
    virtual void record(const ::vk::raii::CommandBuffer& cmd, const render::ColorTarget& target,
                        vk::ImageState after, int slot, const Controls& controls) = 0;
    // Whether the last frame prepared drew the shading before because the controls' new one (a
    // learner's save) is being built on other threads: its pipelines compiled, their code
    // drawn on the cache warmer's lane. The loop paces the frames meanwhile (WindowLoop::pace).
    virtual bool buildingShading() const { return false; }
    // The window's title for the controls' state and the median frame time.
    virtual std::string title(const Controls& controls, double frameMs) const = 0;
    // The pass times of the last frame recorded into `slot` (the panel's GPU graph), once the
    // slot's fence has signalled; none where the view does not time its passes.
    virtual std::optional<render::PassTimes> gpuTimes(int /*slot*/) const { return std::nullopt; }
    // Whether the frames from now on write timestamps (only while the panel shows them).
    virtual void setTiming(bool /*on*/) {}
    // The radiance of the last frame prepared with `linear` (a oneSetting() view's), as a
    // handle read later (ShotWriter's thread).
    virtual render::LinearReadback linear() const { return {}; }
};

} // namespace halfway::app
