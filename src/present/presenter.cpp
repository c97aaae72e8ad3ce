// What every presenter shares: the test faults read from the environment, the idle guard and
// the stage clock of the --verbose summary.
#include "present/presenter.h"

#include <algorithm>
#include <cstdlib>
#include <sstream>

#include "base/error.h"

namespace halfway::present {

void waitIdleQuietly(const ::vk::raii::Device& device) {
    try {
        device.waitIdle();
    } catch (const ::vk::SystemError&) { // a lost device has nothing left to wait for
    }
}

namespace {

// A frame number, or a comma-separated list of them, from environment variable `name`.
std::set<int> framesFromEnvironment(const char* name) {
    std::set<int> frames;
    const char* value = std::getenv(name);
    if (!value) return frames;
    std::istringstream list(value);
    for (std::string item; std::getline(list, item, ',');) {
        std::size_t used = 0;
        int frame = -1;
        try {
            frame = std::stoi(item, &used);
        } catch (const std::exception&) {
        }
        if (frame < 0 || used != item.size())
            throwInput(std::string(name) + ": \"" + value +
                       "\" is not a frame number or a comma-separated list of them");
        frames.insert(frame);
    }
    return frames;
}

} // namespace

TestFaults TestFaults::fromEnvironment() {
    TestFaults faults{.outOfDateAt = framesFromEnvironment("HALFWAY_TEST_OUT_OF_DATE_AT")};
    const std::set<int> errorAt = framesFromEnvironment("HALFWAY_TEST_ACQUIRE_ERROR_AT");
    if (errorAt.size() > 1) throwInput("HALFWAY_TEST_ACQUIRE_ERROR_AT: one frame, not a list");
    if (!errorAt.empty()) faults.acquireErrorAt = *errorAt.begin();
    return faults;
}

IdleGuard::~IdleGuard() {
    waitIdleQuietly(device);
}

StageClock::StageClock(std::vector<std::string> stages)
    : names_(std::move(stages)), current_(names_.size(), 0.0), frames_(names_.size()) {}

void StageClock::lap(std::size_t stage) {
    const auto now = Clock::now();
    current_[stage] += std::chrono::duration<double, std::milli>(now - mark_).count();
    mark_ = now;
}

void StageClock::endFrame() {
    if (ended_++ >= 2)
        for (std::size_t i = 0; i < names_.size(); ++i)
            frames_[i].push_back(current_[i]);
    std::fill(current_.begin(), current_.end(), 0.0);
}

std::string StageClock::summary() const {
    if (frames_.empty() || frames_[0].empty()) return {};
    std::ostringstream out;
    out << "frame stages over " << frames_[0].size() << " frames, median ms:";
    out.setf(std::ios::fixed);
    out.precision(3);
    for (std::size_t i = 0; i < names_.size(); ++i) {
        std::vector<double> v = frames_[i];
        std::nth_element(v.begin(), v.begin() + std::ptrdiff_t(v.size() / 2), v.end());
        out << " " << names_[i] << " " << v[v.size() / 2];
    }
    return out.str();
}

} // namespace halfway::present
