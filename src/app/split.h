// Split view: one scene under two settings side by side (`--split LEFT RIGHT`), the composed
// image and the difference map; shared by `halfway render` and the window.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "app/cli_options.h"
#include "image/image.h"

namespace halfway::app {

// The per-image render options a side of --split may set, by their names without dashes.
inline constexpr std::array<const char*, 10> kSplitOptions = {
    "specular",    "shininess",      "attenuation",  "gamma",  "transfer",
    "gamma-value", "texture-decode", "intermediate", "shader", "view"};

// One side of --split, "NAME=VALUE,NAME=VALUE" (e.g. "specular=blinn-phong,shininess=4"): the
// command line's render options with the side's given over them, parsed by the same CLI11
// definitions as `--NAME VALUE`. `side` ("left", "right") names it in errors (exit 2).
RenderOptions splitSideOptions(const RenderOptions& base, const std::string& spec,
                               const std::string& side);

// Both sides prepared as if each side's options had been given alone on the command line
// (so `gamma=off` brings the texture decode `none` that it implies).
struct SplitSides {
    RenderOptions options[2];
    Prepared prepared[2];
};
SplitSides prepareSplit(const std::string& sceneFile, const RenderOptions& base,
                        const std::vector<std::string>& specs);

// One line naming a side's settings, e.g. "Phong 1, gamma srgb, decode hardware, att 1/d^2".
std::string describeSide(const Prepared& side);

// The divider's columns [begin, end) in an image `width` wide with the divider at `center`:
// kDividerWidth wide (less at the image's edges).
inline constexpr int kDividerWidth = 4;
struct Columns {
    int begin = 0, end = 0;
};
Columns dividerColumns(int width, int center);
// Paints the divider (dark outside, light inside, so it shows on any image) over `image`.
void drawDivider(image::Image8& image, Columns divider);

// Columns [0, divider.begin) of `left`, [divider.end, width) of `right`, the divider between.
image::Image8 composeSplit(const image::Image8& left, const image::Image8& right, Columns divider);

// |left − right| of the display codes per pixel, the largest over R, G and B.
struct CodeDifference {
    int width = 0, height = 0;
    std::vector<std::uint8_t> codes;
    int max = 0;
};
CodeDifference codeDifference(const image::Image8& left, const image::Image8& right);

// The heat map's colour of a difference d of `max` (0 black; then blue, magenta, orange, white).
std::array<std::uint8_t, 3> heatColor(int d, int max);
// The difference as a heat map, width × (height + kScaleBarHeight): the map, then under it a
// scale bar from 0 to the largest difference, labelled "0" and "N codes".
inline constexpr int kScaleBarHeight = 28;
image::Image8 differenceMap(const CodeDifference& difference);
// The scale bar alone, over columns [x0, x1) and rows [y, y + kScaleBarHeight) of `image`.
void drawScaleBar(image::Image8& image, int x0, int x1, int y, int max);

} // namespace halfway::app
