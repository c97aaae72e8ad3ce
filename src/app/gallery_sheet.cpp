// Laying out gallery tiles and drawing their captions over them.
#include "app/gallery_sheet.h"

#include <algorithm>
#include <cstdint>
#include <vector>

#include "base/error.h"
#include "image/draw.h"

namespace halfway::app {
namespace {

constexpr int kPadding = 8;         // left margin of the text and its top offset in the strip
constexpr int kSeparator = 2;       // dark line between neighbouring tiles, so labels do not run on
constexpr std::uint8_t kStrip = 24; // the strip's grey: dark, yet distinct from a black image

} // namespace

image::Image8 composeSheet(const std::vector<Tile>& tiles, int columns) {
    if (tiles.empty() || columns < 1) throwIo("gallery: a sheet needs tiles and columns");
    int w = tiles.front().image.width, h = tiles.front().image.height;
    for (const Tile& tile : tiles)
        if (tile.image.width != w || tile.image.height != h)
            throwIo("gallery: the tiles of a sheet differ in size");
    int rows = (int(tiles.size()) + columns - 1) / columns;
    image::Image8 sheet{.width = w * columns, .height = h * rows};
    sheet.rgba.assign(std::size_t(sheet.width) * sheet.height * 4, 0);
    for (std::size_t i = 0; i < sheet.rgba.size(); i += 4)
        sheet.rgba[i + 3] = 255;
    for (std::size_t t = 0; t < tiles.size(); ++t) {
        int ox = int(t % columns) * w, oy = int(t / columns) * h;
        for (int y = 0; y < h; ++y)
            std::copy_n(&tiles[t].image.rgba[std::size_t(y) * w * 4], std::size_t(w) * 4,
                        &sheet.rgba[(std::size_t(oy + y) * sheet.width + ox) * 4]);
        image::fillRect(sheet, ox, oy, ox + w, oy + kLabelStrip, kStrip);
        if (ox > 0) image::fillRect(sheet, ox, oy, ox + kSeparator, oy + h, 0);
        if (oy > 0) image::fillRect(sheet, ox, oy, ox + w, oy + kSeparator, 0);
        // The glyphs span 9 font pixels from capital top to descender: centred in the strip.
        image::drawText(sheet, ox + kPadding, oy + (kLabelStrip - 9 * image::kFontScale) / 2,
                        ox + w - kPadding, tiles[t].label);
    }
    return sheet;
}

} // namespace halfway::app
