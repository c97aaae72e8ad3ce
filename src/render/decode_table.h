// The device's own sRGB decode of every 8-bit code, read back once per run (contract: textured
// comparisons decode through the device's table, not the exact curve).
#pragma once

#include <array>

#include "vk/context.h"

namespace halfway::render {

std::array<double, 256> readSrgbDecodeTable(const vk::Context& context);

} // namespace halfway::render
