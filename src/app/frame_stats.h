// The summary of a series of frame times that `render --timing` and `bench` report.
#pragma once

#include <algorithm>
#include <vector>

namespace halfway::app {

struct FrameStats {
    double median = 0, min = 0, max = 0;
};

// Median (the mean of the middle two for an even count), least and greatest; values non-empty.
inline FrameStats frameStats(std::vector<double> values) {
    std::sort(values.begin(), values.end());
    const std::size_t n = values.size();
    const double median = n % 2 ? values[n / 2] : (values[n / 2 - 1] + values[n / 2]) / 2;
    return {median, values.front(), values.back()};
}

} // namespace halfway::app
