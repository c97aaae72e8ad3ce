// The presenter of a CPU device on X11: each frame is rendered into host memory the X server
// shares (MIT-SHM), straight into a linear image over it or into an image copied there, and put
// into the window with XShmPutImage, as llvmpipe's GLX does; XPutImage down the socket where the
// server cannot share memory.
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "present/presenter.h"
#include "vk/resources.h"

namespace halfway::present {

// A window on an X11 display, as the window system (app/) names it: window ids are global to
// the server, so the presenter draws into it over its own connection.
struct X11Target {
    std::string display; // the display name, e.g. ":1"
    unsigned long window = 0;
};

class ShmPresenter final : public Presenter {
  public:
    // Throws Error(NoDevice) when the device cannot import host memory
    // (VK_EXT_external_memory_host, enabled by ContextOptions::hostMemoryImport) or the window's
    // visual is not 24-bit TrueColor with 32-bit BGRX pixels; Error(Io) when the display does
    // not open.
    ShmPresenter(const vk::Context& context, const X11Target& target, int framesInFlight,
                 bool vsync, TestFaults faults = {}, Log log = {});
    ~ShmPresenter() override;
    ShmPresenter(const ShmPresenter&) = delete;
    ShmPresenter& operator=(const ShmPresenter&) = delete;

    bool prepare(::vk::Extent2D framebuffer, bool srgb, bool force) override;
    ::vk::Format format() const override { return format_; }
    ::vk::Extent2D extent() const override { return extent_; }
    bool viewsEitherEncoding() const override { return direct_; }
    std::optional<Frame> begin(int number, bool screenshot) override;
    // Copies the image into the slot's host memory, submits, waits for the frame and puts it;
    // with vsync, also waits until the server has copied it.
    void present(const Frame& frame) override;
    // The bytes put into the window (the slot's host memory), as RGBA.
    image::Image8 screenshot() override;

    // SysV segments this process holds, counted by the system (/proc/sysvipc/shm), not by the
    // presenter: a segment leaked by it or still attached by the server shows here.
    static int segmentsHeld();

  private:
    struct X11;        // the connection, window, GC and MIT-SHM state (Xlib stays in the .cpp)
    struct HostMemory; // one frame's bytes: a shared segment, or aligned memory for XPutImage
    struct Slot;
    enum Stage : std::size_t { Fence, Completion, Record, Render, Put, Sync };

    void waitForCompletion(Slot& slot);
    void destroySlots();

    const vk::Context& context_;
    bool vsync_;
    bool direct_ = false; // the renderer draws into the imported memory, no copy
    TestFaults faults_;
    Log log_;
    StageClock clock_{{"fence", "completion", "record", "render", "put", "sync"}};
    bool stale_ = true;
    bool srgb_ = false;
    int shotSlot_ = -1;
    ::vk::Format format_ = ::vk::Format::eUndefined;
    ::vk::Extent2D extent_{};
    ::vk::DeviceSize hostAlignment_ = 4096;
    // Members in creation order; destruction runs bottom-up: the slots' memory goes before the
    // connection that detaches it.
    std::unique_ptr<X11> x11_;
    std::vector<::vk::raii::CommandBuffer> cmds_;
    std::vector<::vk::raii::Fence> fences_;
    std::vector<std::unique_ptr<Slot>> slots_;
};

} // namespace halfway::present
