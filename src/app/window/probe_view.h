// The window's pixel probe: the pixel (pinned by --probe or a click, else the one under the
// pointer), the reference's numbers there for the panel, and what the device drew there for the
// exit line.
#pragma once

#include <chrono>
#include <optional>
#include <string>

#include "app/probe_report.h"
#include "app/window/controls.h"
#include "app/window/panel.h"
#include "image/image.h"
#include "reference/probe.h"

namespace halfway::app {

class ProbeView {
  public:
    // `pin`: --probe's "X,Y" (empty: none), checked against the window's first size.
    ProbeView(const std::string& pin, int width, int height);

    void pin(Pixel pixel) { pinned_ = pixel; } // a click
    const std::optional<Pixel>& pinned() const { return pinned_; }

    // The probe at the pinned pixel, else at `hovered`, for the controls' settings in a
    // framebuffer `width` × `height`. It is the reference's, in double, recomputed only when the
    // pixel, the settings or the camera change, and at most every 0.25 s while it follows the
    // pointer.
    void update(const Controls& controls, std::optional<Pixel> hovered, int width, int height);
    // The panel's rows for the last probe; empty before one.
    const ProbeReport& report() const { return report_; }

    // What the device drew at the pinned pixel: `codes` (the frame before the panel) and, when
    // given, the linear radiance (else NaN).
    void readDevice(const image::Image8& codes, const image::ImageF* linear);
    // `,"probe":{...}` for the exit line (the pinned pixel's, as `halfway probe --json` prints
    // it), or empty without one.
    std::string exitField() const;

  private:
    using Clock = std::chrono::steady_clock;
    std::optional<Pixel> pinned_;
    std::optional<reference::PixelProbe> probed_;
    std::string probedKey_; // the pixel, size, camera and settings probed_ was made for
    Clock::time_point lastTime_ = Clock::now();
    ProbeReport report_;
    std::optional<DevicePixel> device_;
};

} // namespace halfway::app
