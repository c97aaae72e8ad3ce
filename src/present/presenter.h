// Presentation: what the window loop asks of a presenter (a surface's swapchain, or shared
// memory put into an X11 window), the frame it records into, injected test faults and the idle
// guard.
#pragma once

#include <chrono>
#include <functional>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "image/image.h"
#include "render/frame_targets.h"
#include "vk/commands.h"
#include "vk/context.h"

namespace halfway::present {

// Waits for the device when it goes out of scope: declared after everything the frames in
// flight use, so that however a loop ends (a throw included) the device is idle first.
struct IdleGuard {
    const ::vk::raii::Device& device;
    ~IdleGuard();
};

// device.waitIdle(), where a lost device (nothing left to wait for) is not an error: for
// destructors.
void waitIdleQuietly(const ::vk::raii::Device& device);

// Faults a test injects (through the window command's hidden --test-faults): what lavapipe under
// Xvfb never does (an out-of-date acquire, a failed one), so that the window's tests reach the
// paths that handle them. Empty by default.
struct TestFaults {
    std::set<int> outOfDateAt; // begin() of each of these frames reports out of date, once
    int acquireErrorAt = -1;   // begin() of this frame throws as a failed acquire would
};

// One frame being recorded: its commands (begun), its frame-in-flight slot, and the image to
// draw into, to be left in `after`.
struct Frame {
    const ::vk::raii::CommandBuffer& cmd;
    int slot;
    std::uint32_t image; // the presenter's own index of `target`
    render::ColorTarget target;
    vk::ImageState after;
    bool screenshot;
};

// --verbose lines of a presenter (without the "halfway: window: " prefix).
using Log = std::function<void(const std::string&)>;

class Presenter {
  public:
    virtual ~Presenter() = default;

    // (Re)creates the images presented when they are stale (out of date), when `force`, or when
    // the framebuffer's extent or the encoding differs; waits for the device first. True when
    // the images changed (a presenter whose images take either encoding may switch views only).
    virtual bool prepare(::vk::Extent2D framebuffer, bool srgb, bool force) = 0;
    virtual ::vk::Format format() const = 0;
    virtual ::vk::Extent2D extent() const = 0;
    // Whether each frame's target also has a view in the other encoding
    // (render::ColorTarget::siblingView).
    virtual bool viewsEitherEncoding() const { return false; }

    // Waits for frame `number`'s slot to be free and takes an image to draw into; null when the
    // images are out of date (the next prepare() recreates them). `screenshot`: the frame is
    // copied out.
    virtual std::optional<Frame> begin(int number, bool screenshot) = 0;
    // Ends the commands, submits them and presents the image.
    virtual void present(const Frame& frame) = 0;
    // The display codes of the last screenshot frame, as RGBA; waits for that frame.
    virtual image::Image8 screenshot() = 0;
};

// Where a presenter's frames spend their time: milliseconds per named stage and frame, summed
// over the stage's laps within the frame, for the --verbose summary at the end.
class StageClock {
  public:
    explicit StageClock(std::vector<std::string> stages);
    void mark() { mark_ = Clock::now(); }
    // Adds the time since the last mark (or lap) to `stage`'s share of this frame.
    void lap(std::size_t stage);
    void endFrame();
    // "NAME MEDIAN ..." per stage, in milliseconds, over the frames after the first two (the
    // frames of the window's exit line); empty before any such frame.
    std::string summary() const;

  private:
    using Clock = std::chrono::steady_clock;
    std::vector<std::string> names_;
    std::vector<double> current_;
    std::vector<std::vector<double>> frames_;
    int ended_ = 0;
    Clock::time_point mark_ = Clock::now();
};

} // namespace halfway::present
