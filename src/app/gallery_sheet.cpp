// Laying out gallery tiles and drawing their captions: stb_easy_font's quads rasterized on the CPU.
#include "app/gallery_sheet.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <vector>

#include <stb/stb_easy_font.h>

#include "base/error.h"

namespace halfway::app {
namespace {

constexpr int kFontScale = 2;       // stb_easy_font's 7-pixel capitals are too small to read at 1×
constexpr int kPadding = 8;         // left margin of the text and its top offset in the strip
constexpr int kSeparator = 2;       // dark line between neighbouring tiles, so labels do not run on
constexpr std::uint8_t kStrip = 24; // the strip's grey: dark, yet distinct from a black image

} // namespace

void fillRect(image::Image8& image, int x0, int y0, int x1, int y1, std::uint8_t value) {
    x0 = std::clamp(x0, 0, image.width), x1 = std::clamp(x1, 0, image.width);
    y0 = std::clamp(y0, 0, image.height), y1 = std::clamp(y1, 0, image.height);
    for (int y = y0; y < y1; ++y)
        for (int x = x0; x < x1; ++x) {
            std::uint8_t* p = &image.rgba[(std::size_t(y) * image.width + x) * 4];
            p[0] = p[1] = p[2] = value;
            p[3] = 255;
        }
}

// Draws `text` in white with its top left corner at (x, y), clipped at column `right` so that a
// long label never spills into the next tile. stb_easy_font emits axis-aligned
// quads on an integer grid, so scaled by an integer they cover whole pixels: filling each
// quad's bounding box is exact.
void drawText(image::Image8& image, int x, int y, int right, const std::string& text) {
    // stb_easy_font indexes its table with (char − 32): anything outside printable ASCII would
    // read out of bounds.
    std::string ascii = text;
    for (char& c : ascii)
        if (c < 32 || c > 126) c = '?';
    // About 270 bytes per character, by stb_easy_font's own estimate; twice that to be safe.
    std::vector<char> vertices(ascii.size() * 600 + 64);
    int quads =
        stb_easy_font_print(0, 0, ascii.data(), nullptr, vertices.data(), int(vertices.size()));
    struct Vertex {
        float x, y, z;
        std::array<std::uint8_t, 4> color;
    };
    static_assert(sizeof(Vertex) == 16);
    const auto* v = reinterpret_cast<const Vertex*>(vertices.data());
    for (int q = 0; q < quads; ++q) {
        float x0 = v[4 * q].x, x1 = x0, y0 = v[4 * q].y, y1 = y0;
        for (int k = 1; k < 4; ++k) {
            x0 = std::min(x0, v[4 * q + k].x), x1 = std::max(x1, v[4 * q + k].x);
            y0 = std::min(y0, v[4 * q + k].y), y1 = std::max(y1, v[4 * q + k].y);
        }
        fillRect(image, x + int(std::lround(x0 * kFontScale)),
                 y + int(std::lround(y0 * kFontScale)),
                 std::min(right, x + int(std::lround(x1 * kFontScale))),
                 y + int(std::lround(y1 * kFontScale)), 255);
    }
}

int textWidth(const std::string& text) {
    std::string ascii = text;
    for (char& c : ascii)
        if (c < 32 || c > 126) c = '?';
    return stb_easy_font_width(ascii.data()) * kFontScale;
}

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
        fillRect(sheet, ox, oy, ox + w, oy + kLabelStrip, kStrip);
        if (ox > 0) fillRect(sheet, ox, oy, ox + kSeparator, oy + h, 0);
        if (oy > 0) fillRect(sheet, ox, oy, ox + w, oy + kSeparator, 0);
        // The glyphs span 9 font pixels from capital top to descender: centred in the strip.
        drawText(sheet, ox + kPadding, oy + (kLabelStrip - 9 * kFontScale) / 2, ox + w - kPadding,
                 tiles[t].label);
    }
    return sheet;
}

} // namespace halfway::app
