// Presentation: the swapchain of a surface, the frames in flight with their commands and sync
// objects, submit and present, and the screenshot copy of a presented image.
#pragma once

#include <optional>
#include <set>
#include <vector>

#include "image/image.h"
#include "present/swapchain.h"
#include "render/renderer.h"
#include "vk/commands.h"
#include "vk/context.h"

namespace halfway::present {

// Waits for the device when it goes out of scope: declared after everything the frames in
// flight use, so that however a loop ends (a throw included) the device is idle first.
struct IdleGuard {
    const ::vk::raii::Device& device;
    ~IdleGuard();
};

// Test-only faults, from HALFWAY_TEST_OUT_OF_DATE_AT=FRAME[,FRAME] and
// HALFWAY_TEST_ACQUIRE_ERROR_AT=FRAME: what lavapipe under Xvfb never does (an out-of-date
// acquire, a failed one), so that the window's tests reach the paths that handle them.
struct TestFaults {
    std::set<int> outOfDateAt; // begin() of each of these frames reports out of date, once
    int acquireErrorAt = -1;   // begin() of this frame throws as a failed acquire would
    // Read from the environment; a malformed value is a usage error naming the variable.
    static TestFaults fromEnvironment();
};

// One frame being recorded: its commands (begun), its frame-in-flight slot, and the acquired
// image to draw into, to be left in `after`.
struct Frame {
    const ::vk::raii::CommandBuffer& cmd;
    int slot;
    std::uint32_t image;
    render::ColorTarget target;
    vk::ImageState after;
    bool screenshot;
};

class Presenter {
  public:
    // The surface is created by the caller (the window system's, app/) and kept here.
    Presenter(const vk::Context& context, ::vk::raii::SurfaceKHR surface, int framesInFlight,
              bool vsync, TestFaults faults = {});
    ~Presenter();
    Presenter(const Presenter&) = delete;
    Presenter& operator=(const Presenter&) = delete;

    // (Re)creates the swapchain when it is stale (suboptimal or out of date), when `force`, or
    // when the framebuffer's extent differs; waits for the device first. True when it did.
    bool prepare(::vk::Extent2D framebuffer, bool srgb, bool force);
    ::vk::Format format() const { return swapchain_.format; }
    ::vk::Extent2D extent() const { return swapchain_.extent; }

    // Waits for frame `number`'s slot to be free and acquires an image; null when the swapchain
    // is out of date (the next prepare() recreates it). `screenshot`: the frame is copied out.
    std::optional<Frame> begin(int number, bool screenshot);
    // Records the screenshot copy (when asked), ends the commands, submits and presents.
    void present(const Frame& frame);
    // The display codes of the last screenshot frame, as RGBA; waits for that frame.
    image::Image8 screenshot();

  private:
    struct FrameSync {
        ::vk::raii::CommandBuffer cmd;
        ::vk::raii::Semaphore acquired;
        ::vk::raii::Fence done;
    };
    const vk::Context& context_;
    bool vsync_;
    TestFaults faults_;
    bool stale_ = true;
    bool srgb_ = false;
    int shotSlot_ = -1;
    // Members in creation order; destruction runs bottom-up.
    ::vk::raii::SurfaceKHR surface_;
    std::vector<FrameSync> frames_;
    Swapchain swapchain_;
    std::optional<vk::Buffer> shotBuffer_;
};

} // namespace halfway::present
