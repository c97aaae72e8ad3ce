// The screenshots' thread: one file after another, in the order the frames asked.
#include "app/window/shot_writer.h"

#include <cstdio>
#include <utility>

namespace halfway::app {

ShotWriter::ShotWriter() : thread_([this] { run(); }) {}

ShotWriter::~ShotWriter() {
    {
        std::lock_guard lock(mutex_);
        stopping_ = true;
    }
    changed_.notify_all();
    thread_.join();
}

void ShotWriter::write(std::filesystem::path png, image::Image8 codes, std::filesystem::path exr,
                       render::LinearReadback linear) {
    {
        std::lock_guard lock(mutex_);
        queue_.push_back({std::move(png), std::move(exr), std::move(codes), std::move(linear)});
    }
    changed_.notify_all();
    rethrow();
}

void ShotWriter::finish() {
    std::unique_lock lock(mutex_);
    changed_.wait(lock, [this] { return queue_.empty() && !busy_; });
    lock.unlock();
    rethrow();
}

void ShotWriter::rethrow() {
    std::lock_guard lock(mutex_);
    if (error_) std::rethrow_exception(std::exchange(error_, nullptr));
}

void ShotWriter::run() {
    std::unique_lock lock(mutex_);
    for (;;) {
        // Stopping, it still writes what was queued: a script's last screenshot included.
        changed_.wait(lock, [this] { return stopping_ || !queue_.empty(); });
        if (queue_.empty()) return;
        Shot shot = std::move(queue_.front());
        queue_.pop_front();
        busy_ = true;
        lock.unlock();
        try {
            // The radiance first: its buffer is free for the renderer again once read.
            const bool exr = bool(shot.linear);
            image::ImageF radiance;
            if (exr) radiance = std::exchange(shot.linear, {}).read();
            image::writePng(shot.png, shot.codes);
            if (exr) image::writeExr(shot.exr, radiance);
            std::fprintf(stderr, "halfway: saved %s%s%s\n", shot.png.string().c_str(),
                         exr ? " and " : "", exr ? shot.exr.string().c_str() : "");
        } catch (...) {
            lock.lock();
            if (!error_) error_ = std::current_exception();
            lock.unlock();
        }
        lock.lock();
        busy_ = false;
        changed_.notify_all();
    }
}

} // namespace halfway::app
