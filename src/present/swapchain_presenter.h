// The presenter of a Vulkan surface: its swapchain, acquire and present over frames in flight,
// and the screenshot copy of a presented image. The path on GPUs, and on any display that is
// not X11.
#pragma once

#include <optional>
#include <vector>

#include "present/presenter.h"
#include "present/swapchain.h"

namespace halfway::present {

class SwapchainPresenter final : public Presenter {
  public:
    // The surface is created by the caller (the window system's, app/) and kept here.
    SwapchainPresenter(const vk::Context& context, ::vk::raii::SurfaceKHR surface,
                       int framesInFlight, bool vsync, TestFaults faults = {}, Log log = {});
    ~SwapchainPresenter() override;
    SwapchainPresenter(const SwapchainPresenter&) = delete;
    SwapchainPresenter& operator=(const SwapchainPresenter&) = delete;

    // Also recreates the swapchain when the last acquire or present said suboptimal.
    bool prepare(::vk::Extent2D framebuffer, bool srgb, bool force) override;
    ::vk::Format format() const override { return swapchain_.format; }
    ::vk::Extent2D extent() const override { return swapchain_.extent; }
    std::optional<Frame> begin(int number, bool screenshot) override;
    // Records the screenshot copy (when asked), ends the commands, submits and presents.
    void present(const Frame& frame) override;
    image::Image8 screenshot() override;

  private:
    struct FrameSync {
        ::vk::raii::CommandBuffer cmd;
        ::vk::raii::Semaphore acquired;
        ::vk::raii::Fence done;
    };
    enum Stage : std::size_t { Fence, Acquire, Record, Submit, QueuePresent };
    const vk::Context& context_;
    bool vsync_;
    TestFaults faults_;
    Log log_;
    StageClock clock_{{"fence", "acquire", "record", "submit", "present"}};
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
