// Contact sheets for `halfway gallery`: rendered tiles laid out in a grid, each captioned with
// its settings in white stb_easy_font text on a dark strip.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "image/image.h"

namespace halfway::app {

struct Tile {
    image::Image8 image; // RGBA8 display codes
    std::string label;   // ASCII; other characters are drawn as '?'
};

// The height of the caption strip across the top of every tile, in pixels.
inline constexpr int kLabelStrip = 28;

// The tiles left to right, top to bottom, `columns` to a row, each captioned over its top
// kLabelStrip rows; all tiles must have the same size. The sheet is columns × rows tiles.
image::Image8 composeSheet(const std::vector<Tile>& tiles, int columns);

} // namespace halfway::app
