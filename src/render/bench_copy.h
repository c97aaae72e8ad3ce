// halfway bench's yardstick pass: a storage-buffer copy of the gamma pass's bytes, timed alone.
#pragma once

#include <vector>

#include "vk/context.h"

namespace halfway::render {

// Milliseconds of bench_copy.comp over `pixels` pixels (8 B read, 4 B written each), one value
// per dispatch after one warm-up dispatch: `gpu` from timestamps around the dispatch, `wall`
// submit to fence (recording included). Both, because lavapipe's timestamps do not wait for a
// dispatch to finish: for a 1080p copy they read 0.1 ms where submit to fence takes 7 ms.
struct CopyTimes {
    std::vector<double> gpu, wall;
};
CopyTimes timeBenchCopy(const vk::Context& context, std::uint32_t pixels, int frames);

} // namespace halfway::render
