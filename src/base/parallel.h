// Work spread over the machine's cores, for the CPU reference's images.
#pragma once

#include <algorithm>
#include <atomic>
#include <cstddef>
#include <thread>
#include <vector>

namespace halfway {

// Calls work(i) for every i in [0, count), on as many threads as the machine has cores (the
// calling one among them). Each thread takes the next `run` indices at a time, so no two
// threads see the same index; returns once every call has returned.
template <class Work> void parallelFor(std::size_t count, std::size_t run, Work&& work) {
    std::atomic<std::size_t> next{0};
    auto worker = [&] {
        for (std::size_t first = next.fetch_add(run); first < count; first = next.fetch_add(run))
            for (std::size_t i = first; i < std::min(first + run, count); ++i)
                work(i);
    };
    const unsigned cores = std::clamp(std::thread::hardware_concurrency(), 1u, 64u);
    std::vector<std::jthread> workers;
    for (unsigned k = 1; k < cores && k * run < count; ++k)
        workers.emplace_back(worker);
    worker();
}

} // namespace halfway
