// An exercise checked live (the window's --exercise): a thread with a Vulkan device of its own
// grades each shader handed to it, so that the window's queue never waits for the check and the
// check never waits for a frame.
#pragma once

#include <condition_variable>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "app/exercise/exercises.h"
#include "render/forward_shading.h"

namespace halfway::app::exercise {

// A grade as the panel shows it.
struct LiveVerdict {
    int serial = 0; // the reload it grades (ShaderReload::serial; 0: the first file)
    bool pass = false;
    std::string summary; // the verdict's last line: PASS..., FAIL: ... matches ..., FAIL: hint
    std::vector<std::string> cases; // a line a case: name, pass or FAIL, mean, peak, share
    std::vector<std::string> lines; // everything `exercise check` prints
    std::string error;              // the check itself failed (no device, a bad mistake file)
    double ms = 0;                  // how long the grade took
};

class LiveCheck {
  public:
    // Starts the thread, which opens its device (the first whose name contains `deviceName`)
    // and renders the references of the exercise's cases. A frame of the shader that runs past
    // `timeout` seconds is waited for (vk::Context::frameOverdue), and the grade gives up on the
    // shader with a verdict that says so.
    LiveCheck(const Exercise& exercise, std::string deviceName, std::string file, double timeout);
    ~LiveCheck();
    LiveCheck(const LiveCheck&) = delete;
    LiveCheck& operator=(const LiveCheck&) = delete;

    // Grades `shading` after whatever grade runs now; a shading submitted before it and not
    // started yet is dropped.
    void submit(std::shared_ptr<const render::ForwardShading> shading, int serial);
    // The newest finished verdict not taken yet; never waits.
    std::optional<LiveVerdict> take();
    // Waits until every submitted shading is graded (a window's scripted last frame).
    void waitIdle();
    // Whether a shading is being graded or waits to be; never waits.
    bool busy() const;
    // The validation layer's messages on the check's device, for the exit code.
    int validationMessages() const;

  private:
    void run();

    const Exercise& exercise_;
    std::string deviceName_, file_;
    double timeout_;
    mutable std::mutex mutex_;
    std::condition_variable wake_, idle_;
    std::shared_ptr<const render::ForwardShading> next_;
    int nextSerial_ = 0;
    bool busy_ = false, stop_ = false;
    int validationMessages_ = 0;
    std::optional<LiveVerdict> result_;
    std::thread thread_;
};

} // namespace halfway::app::exercise
