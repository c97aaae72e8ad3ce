// Drawing over an Image8 on the CPU: grey rectangles, stb_easy_font text, and the palette every
// heat map uses (the split view's difference map, compare's error map).
#pragma once

#include <array>
#include <cstdint>
#include <string>

#include "image/image.h"

namespace halfway::image {

// stb_easy_font's 7-pixel capitals are too small to read at 1×: text is drawn at twice that.
inline constexpr int kFontScale = 2;

// Fills [x0, x1) × [y0, y1), clipped to the image, with the grey `value` (alpha 255).
void fillRect(Image8& image, int x0, int y0, int x1, int y1, std::uint8_t value);
// Draws `text` in white, kFontScale× stb_easy_font (about 18 pixels from capital top to
// descender), its top left corner at (x, y), clipped at column `right`.
void drawText(Image8& image, int x, int y, int right, const std::string& text);
// The width `text` takes when drawn.
int textWidth(const std::string& text);

// The heat maps' colour of a value d on a scale from 0 to `max`: black at 0 (and for max 0);
// then dark blue, magenta, orange, and white at `max` and above.
std::array<std::uint8_t, 3> heatColor(int d, int max);

} // namespace halfway::image
