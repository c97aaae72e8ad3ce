// Rectangles, text (stb_easy_font's quads rasterized on the CPU) and the heat-map palette.
#include "image/draw.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include <stb/stb_easy_font.h>

namespace halfway::image {

void fillRect(Image8& image, int x0, int y0, int x1, int y1, std::uint8_t value) {
    x0 = std::clamp(x0, 0, image.width), x1 = std::clamp(x1, 0, image.width);
    y0 = std::clamp(y0, 0, image.height), y1 = std::clamp(y1, 0, image.height);
    for (int y = y0; y < y1; ++y)
        for (int x = x0; x < x1; ++x) {
            std::uint8_t* p = &image.rgba[(std::size_t(y) * image.width + x) * 4];
            p[0] = p[1] = p[2] = value;
            p[3] = 255;
        }
}

// Clipped at column `right` so that a long label never spills into its neighbour.
// stb_easy_font emits axis-aligned quads on an integer grid, so scaled by an integer they cover
// whole pixels: filling each quad's bounding box is exact.
void drawText(Image8& image, int x, int y, int right, const std::string& text) {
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

std::array<std::uint8_t, 3> heatColor(int d, int max) {
    if (d <= 0 || max <= 0) return {0, 0, 0};
    // Any value above 0 is visibly not black: the scale starts at a dark blue.
    struct Stop {
        double t, r, g, b;
    };
    constexpr Stop stops[] = {
        {0, 30, 30, 170}, {0.33, 190, 30, 170}, {0.67, 255, 150, 20}, {1, 255, 255, 230}};
    const double t = std::clamp(double(d) / max, 0.0, 1.0);
    int k = 0;
    while (k < 2 && t > stops[k + 1].t)
        ++k;
    const Stop &a = stops[k], &b = stops[k + 1];
    const double s = (t - a.t) / (b.t - a.t);
    auto mix = [s](double x, double y) { return std::uint8_t(std::lround(x + (y - x) * s)); };
    return {mix(a.r, b.r), mix(a.g, b.g), mix(a.b, b.b)};
}

} // namespace halfway::image
