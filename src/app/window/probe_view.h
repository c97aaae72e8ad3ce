// The window's pixel probe: the pixel (pinned by --probe or a click, else the one under the
// pointer), the reference's numbers there for the panel, and the code each frame drew at the
// pinned pixel beside the reference's (the panel's and the exit line's).
#pragma once

#include <array>
#include <chrono>
#include <optional>
#include <string>
#include <vector>

#include "app/probe_report.h"
#include "app/window/controls.h"
#include "app/window/panel.h"
#include "image/image.h"
#include "reference/probe.h"
#include "render/frame_targets.h"
#include "render/pixel_readback.h"
#include "vk/context.h"

namespace halfway::app {

class ProbeView {
  public:
    // `pin`: --probe's "X,Y" (empty: none), checked against the window's first size; `slots`:
    // the frames in flight, each copying the pinned pixel into a buffer of its own.
    ProbeView(const vk::Context& context, int slots, const std::string& pin, int width, int height);

    void pin(Pixel pixel) { pinned_ = pixel; } // a click
    const std::optional<Pixel>& pinned() const { return pinned_; }

    // The probe at the pinned pixel, else at `hovered`, for the controls' settings in a
    // framebuffer `width` × `height`. It is the reference's, in double, recomputed only when the
    // pixel, the settings or the camera change, and at most every 0.25 s while it follows the
    // pointer.
    void update(const Controls& controls, std::optional<Pixel> hovered, int width, int height);
    // The panel's rows for the last probe, with the code drawn there; empty before one.
    const ProbeReport& report() const { return report_; }

    // The pixel whose drawn code a frame of `extent` copies: the pinned one, where it lies
    // inside the frame.
    std::optional<Pixel> drawnPixel(::vk::Extent2D extent) const;
    // Copies `pixel` of frame `frame`'s image (drawn by a learner's shader or by halfway's)
    // into slot `slot`, between the frame's passes and the panel; the image goes from `before`
    // to `after`.
    void recordDrawn(const ::vk::raii::CommandBuffer& cmd, int slot, Pixel pixel, ::vk::Image image,
                     ::vk::Format format, vk::ImageState before, vk::ImageState after, bool learner,
                     int frame);
    // Slot `slot`'s frame is done (its fence waited for): the code it copied is the one shown.
    void takeDrawn(int slot);
    // The radiance of frame `frame` (a screenshot's EXR) at the pinned pixel, for the exit line.
    void readRadiance(const render::LinearReadback& linear, int frame);
    // `,"probe":{...}` for the exit line (the pinned pixel's, as `halfway probe --json` prints
    // it, its device entry the last code drawn there), or empty without one.
    std::string exitField() const;

  private:
    using Clock = std::chrono::steady_clock;
    void rebuildReport();
    std::optional<Pixel> pinned_;
    std::optional<reference::PixelProbe> probed_;
    std::string probedKey_; // the pixel, size, camera and settings probed_ was made for
    Clock::time_point lastTime_ = Clock::now();
    ProbeReport reference_; // the reference's rows
    ProbeReport report_;    // and the drawn code's
    // What each slot's frame copied, and the last copy read back.
    struct Drawn {
        Pixel pixel;
        bool learner = false;
        int frame = 0;
        std::array<int, 3> code{};
    };
    render::PixelReadback readback_;
    std::vector<std::optional<Drawn>> slots_;
    std::optional<Drawn> drawn_;
    struct Radiance {
        Pixel pixel;
        int frame = 0;
        std::array<double, 3> value{};
    };
    std::optional<Radiance> radiance_;
};

} // namespace halfway::app
