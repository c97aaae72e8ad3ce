// The split view's images on the CPU, shared by `halfway render --split` and the window: the
// divider, the two sides composed, and the heat map of their difference with its scale bar.
#pragma once

#include <cstdint>
#include <vector>

#include "image/image.h"

namespace halfway::compose {

// The divider between the sides: columns [begin, end), kDividerWidth wide (less at the image's
// edges), dark at its two edges and light inside so that it shows over any image.
inline constexpr int kDividerWidth = 4;
struct Columns {
    int begin = 0, end = 0;
};
// The divider's columns in an image `width` wide with the divider at `center`.
Columns dividerColumns(int width, int center);
// The grey code of column x of the divider: 0 at its edges, 230 inside. The window's frame and
// the CPU's images paint it from here.
std::uint8_t dividerShade(Columns divider, int x);
// Paints the divider over `image`.
void drawDivider(image::Image8& image, Columns divider);

// Columns [0, divider.begin) of `left`, [divider.end, width) of `right`, the divider between.
image::Image8 composeSplit(const image::Image8& left, const image::Image8& right, Columns divider);

// |left − right| of the display codes per pixel, the largest over R, G and B (the same for
// B, G, R images).
struct CodeDifference {
    int width = 0, height = 0;
    std::vector<std::uint8_t> codes;
    int max = 0;
};
CodeDifference codeDifference(const image::Image8& left, const image::Image8& right);

// The difference as a heat map (image::heatColor over 0 … the largest difference), width ×
// (height + kScaleBarHeight): the map, then under it a scale bar from 0 to the largest
// difference, labelled "0" and "N codes".
inline constexpr int kScaleBarHeight = 28;
image::Image8 differenceMap(const CodeDifference& difference);
// The scale bar alone, over columns [x0, x1) and rows [y, y + kScaleBarHeight) of `image`.
void drawScaleBar(image::Image8& image, int x0, int x1, int y, int max);

} // namespace halfway::compose
