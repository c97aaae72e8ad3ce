// Out-of-memory as a message that names what was being allocated and how much (exit 1), never a
// bare std::bad_alloc: the bytes a command's images need, checked before any is allocated, and
// large allocations that fail anyway.
#pragma once

#include <sys/mman.h>
#include <sys/resource.h>
#include <sys/sysinfo.h>
#include <unistd.h>

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <new>
#include <string>
#include <utility>

#include "base/error.h"

namespace halfway {

// "4 GiB", "768 MiB", "12 KiB": binary units, three significant digits at most.
inline std::string bytesText(std::uint64_t bytes) {
    const char* units[] = {"bytes", "KiB", "MiB", "GiB", "TiB"};
    double value = double(bytes);
    int unit = 0;
    while (value >= 1024 && unit < 4)
        value /= 1024, ++unit;
    char text[32];
    std::snprintf(text, sizeof text, value < 10 && unit > 0 ? "%.1f %s" : "%.0f %s", value,
                  units[unit]);
    std::string s = text;
    if (auto dot = s.find(".0 "); dot != std::string::npos) s.erase(dot, 2); // "4.0 GiB" -> "4 GiB"
    return s;
}

// "16384×16384": an image's size in messages.
inline std::string pixelsText(long long width, long long height) {
    return std::to_string(width) + "×" + std::to_string(height);
}

// The most memory this process can have: its address-space limit (RLIMIT_AS) or the machine's
// memory and swap, whichever is smaller. On a CPU Vulkan driver device memory is host memory
// too, so this bounds both.
inline std::uint64_t memoryLimit() {
    std::uint64_t limit = std::numeric_limits<std::uint64_t>::max();
    rlimit as{};
    if (::getrlimit(RLIMIT_AS, &as) == 0 && as.rlim_cur != RLIM_INFINITY)
        limit = std::min<std::uint64_t>(limit, as.rlim_cur);
    struct sysinfo info {};
    if (::sysinfo(&info) == 0)
        limit = std::min<std::uint64_t>(limit, (std::uint64_t(info.totalram) + info.totalswap) *
                                                   info.mem_unit);
    return limit;
}

// Throws the out-of-memory error for `what` ("--width 16384 --height 16384: the float target")
// needing `bytes`.
[[noreturn]] inline void throwOutOfMemory(const std::string& what, std::uint64_t bytes) {
    throw Error(ExitCode::Internal, what + " needs " + bytesText(bytes) + ": not enough memory");
}

// Gives every page of [data, data + bytes) its frame now, without a fault per page
// (MADV_POPULATE_WRITE, Linux 5.14). Fresh memory is otherwise given its pages one fault at a
// time by whatever touches it first: about 10 µs a fault in a virtual machine, 9 ms for the
// 900 pages of a 1280x720 frame, which would fall in the first frame drawn into it. False
// where the kernel cannot (too old, or out of memory): the pages then come at first touch.
inline bool populatePages(void* data, std::size_t bytes) {
#ifdef MADV_POPULATE_WRITE
    const std::uintptr_t page = std::uintptr_t(::sysconf(_SC_PAGESIZE));
    const std::uintptr_t from = std::uintptr_t(data) / page * page;
    const std::uintptr_t to = (std::uintptr_t(data) + bytes + page - 1) / page * page;
    return ::madvise(reinterpret_cast<void*>(from), to - from, MADV_POPULATE_WRITE) == 0;
#else
    (void)data, (void)bytes;
    return false;
#endif
}

// make(), with std::bad_alloc turned into the error that names `what` and `bytes`.
template <typename Make>
decltype(auto) allocating(const std::string& what, std::uint64_t bytes, Make&& make) {
    try {
        return std::forward<Make>(make)();
    } catch (const std::bad_alloc&) {
        throwOutOfMemory(what, bytes);
    }
}

} // namespace halfway
