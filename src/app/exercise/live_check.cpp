// The live check's thread: its own device and Grader, one grade at a time, the newest shading.
#include "app/exercise/live_check.h"

#include <atomic>
#include <chrono>
#include <cstdio>

#include "app/cli_options.h"
#include "app/exercise/grader.h"
#include "base/error.h"

namespace halfway::app::exercise {

LiveCheck::LiveCheck(const Exercise& exercise, std::string deviceName, std::string file,
                     double timeout)
    : exercise_(exercise), deviceName_(std::move(deviceName)), file_(std::move(file)),
      timeout_(timeout) {
    thread_ = std::thread([this] { run(); });
}

LiveCheck::~LiveCheck() {
    {
        std::lock_guard lock(mutex_);
        stop_ = true;
    }
    wake_.notify_all();
    thread_.join();
}

void LiveCheck::submit(std::shared_ptr<const render::ForwardShading> shading, int serial) {
    {
        std::lock_guard lock(mutex_);
        next_ = std::move(shading);
        nextSerial_ = serial;
    }
    wake_.notify_all();
}

std::optional<LiveVerdict> LiveCheck::take() {
    std::lock_guard lock(mutex_);
    return std::exchange(result_, std::nullopt);
}

void LiveCheck::waitIdle() {
    std::unique_lock lock(mutex_);
    idle_.wait(lock, [this] { return (!next_ && !busy_) || stop_; });
}

bool LiveCheck::busy() const {
    std::lock_guard lock(mutex_);
    return next_ || busy_;
}

int LiveCheck::validationMessages() const {
    std::lock_guard lock(mutex_);
    return validationMessages_;
}

void LiveCheck::run() {
    std::atomic<bool> overdue{false};
    std::optional<vk::Context> context;
    std::optional<Grader> grader;
    std::string failed; // why the check cannot run at all
    try {
        context.emplace(openDevice(deviceName_, {}));
        context->frameTimeoutSeconds = timeout_;
        context->frameTimeoutCause = "the shader " + file_;
        // A frame past the timeout is waited for (a CPU device ends it), and the grade then
        // gives up on the shader: the window goes on.
        context->frameOverdue = [&overdue] { overdue = true; };
        grader.emplace(*context, exercise_,
                       GradeOptions{.cache = defaultCacheDirectory(),
                                    .abandon = [&overdue] { return overdue.load(); }});
    } catch (const std::exception& e) {
        failed = e.what();
    }
    std::unique_lock lock(mutex_);
    for (;;) {
        wake_.wait(lock, [this] { return next_ || stop_; });
        if (stop_) break;
        auto shading = std::exchange(next_, nullptr);
        LiveVerdict v{.serial = nextSerial_};
        busy_ = true;
        lock.unlock();
        const auto start = std::chrono::steady_clock::now();
        if (!failed.empty()) {
            v.error = failed;
        } else {
            try {
                const Verdict verdict = grader->grade(shading);
                v.pass = verdict.pass;
                v.lines = grader->describe(verdict, file_);
                v.summary = v.lines.back();
                for (const CaseResult& r : verdict.cases) {
                    char line[160];
                    std::snprintf(line, sizeof line, "%s: %s, peak %d, mean %.3f, %.2f%% > 1",
                                  r.spec->name.c_str(), r.pass ? "pass" : "FAIL", r.figures.codeMax,
                                  r.figures.codeMean, 100 * r.figures.shareOverOneCode);
                    v.cases.push_back(line);
                }
            } catch (const std::exception& e) {
                v.error = e.what();
            }
            if (overdue.exchange(false)) {
                char line[200];
                std::snprintf(line, sizeof line,
                              "%s did not finish a frame within %g s (--timeout): it may loop for "
                              "ever; the check gave up on it",
                              file_.c_str(), timeout_);
                v.error = line;
            }
        }
        v.ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start)
                   .count();
        lock.lock();
        busy_ = false;
        if (context) validationMessages_ = context->validationMessages();
        result_ = std::move(v);
        idle_.notify_all();
    }
}

} // namespace halfway::app::exercise
