// The pixel probe's pieces shared by `halfway probe` and the window: the X,Y argument, the
// device's values at the pixel and the JSON object both print.
#pragma once

#include <array>
#include <optional>
#include <string>

#include <nlohmann/json.hpp>

#include "reference/probe.h"

namespace halfway::app {

struct Pixel {
    long long x = 0, y = 0;
    bool operator==(const Pixel&) const = default;
};
// "X,Y" as two integers; a usage error naming `option` otherwise.
Pixel parsePixel(const std::string& text, const std::string& option);
// A usage error naming `option` when the pixel lies outside a width × height image.
void checkPixel(const Pixel& pixel, const std::string& option, const std::string& text, int width,
                int height);

// What the device drew at the pixel.
struct DevicePixel {
    std::array<int, 3> code{};
    std::array<double, 3> radiance{};
};

// docs/cli.md's probe object; `device` is left out when there is none.
nlohmann::json probeJson(const reference::PixelProbe& probe,
                         const std::optional<DevicePixel>& device);

} // namespace halfway::app
