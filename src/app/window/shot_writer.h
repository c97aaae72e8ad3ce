// The window's screenshots written on a thread of their own: a PNG and an EXR of 1280x720 take
// ~430 ms to encode, and the radiance's read into an image 12-23 ms, which the frame that asked
// for them must not wait for.
#pragma once

#include <condition_variable>
#include <deque>
#include <exception>
#include <filesystem>
#include <mutex>
#include <optional>
#include <thread>

#include "image/image.h"
#include "render/frame_targets.h"

namespace halfway::app {

class ShotWriter {
  public:
    ShotWriter();
    // Waits for the files queued (their errors are lost here: call finish() to hear them).
    ~ShotWriter();
    ShotWriter(const ShotWriter&) = delete;
    ShotWriter& operator=(const ShotWriter&) = delete;

    // Queues `codes` as a PNG at `png` and, when given, the radiance `linear` holds (read here,
    // on the thread) as an EXR at `exr`; each file is announced on stderr ("halfway: saved
    // ...") once written. Throws the error of a write that failed since the last call.
    void write(std::filesystem::path png, image::Image8 codes, std::filesystem::path exr = {},
               render::LinearReadback linear = {});
    // Waits until every file queued is written; throws the first write's error.
    void finish();

  private:
    struct Shot {
        std::filesystem::path png, exr;
        image::Image8 codes;
        render::LinearReadback linear;
    };
    void run();
    void rethrow();

    std::mutex mutex_;
    std::condition_variable changed_;
    std::deque<Shot> queue_;
    bool busy_ = false, stopping_ = false;
    std::exception_ptr error_;
    std::thread thread_; // last: it starts once the members it reads exist
};

} // namespace halfway::app
