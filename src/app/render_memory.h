// The memory a command's images need at its --width and --height, refused before any image is
// allocated when it cannot fit (exit 1, naming the options, each image and the total).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "base/error.h"
#include "base/memory.h"

namespace halfway::app {

struct RenderMemory {
    bool display = false;             // the 8-bit display image (--png, --diff, compare)
    bool linear = false;              // the float32 radiance (--exr, compare)
    std::uint64_t referenceBytes = 0; // per pixel, for the CPU reference (compare)
    int copies = 1;                   // renders held at once (--split: two)
};

inline void checkRenderMemory(int width, int height, const RenderMemory& m) {
    const std::uint64_t pixels = std::uint64_t(width) * std::uint64_t(height);
    std::vector<std::string> parts;
    std::uint64_t total = 0;
    auto add = [&](const std::string& name, std::uint64_t bytesPerPixel, int held,
                   const std::string& how) {
        parts.push_back(name + " (" + bytesText(pixels * bytesPerPixel) + how + ")");
        total += pixels * bytesPerPixel * std::uint64_t(held);
    };
    // The display image is an attachment, its readback, the host copy and the PNG's rows; the
    // float target an attachment, its readback and the host copy.
    if (m.display) add("the display image", 4, 4 * m.copies, ", held four times");
    if (m.linear) add("the float target", 16, 3 * m.copies, ", held three times");
    if (m.referenceBytes > 0) add("the CPU reference", m.referenceBytes, 1, "");
    const std::uint64_t limit = memoryLimit();
    if (total <= limit) return;
    std::string list;
    for (std::size_t i = 0; i < parts.size(); ++i)
        list += (i == 0 ? "" : i + 1 == parts.size() ? " and " : ", ") + parts[i];
    throw Error(ExitCode::Internal,
                "--width " + std::to_string(width) + " --height " + std::to_string(height) + ": " +
                    list + (parts.size() == 1 ? " needs " : " need ") + bytesText(total) +
                    ", more than the " + bytesText(limit) + " this process can have");
}

} // namespace halfway::app
