// What every presenter shares: the idle guard and the stage clock of the --verbose summary.
#include "present/presenter.h"

#include <algorithm>
#include <sstream>

namespace halfway::present {

void waitIdleQuietly(const ::vk::raii::Device& device) {
    try {
        device.waitIdle();
    } catch (const ::vk::SystemError&) { // a lost device has nothing left to wait for
    }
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
