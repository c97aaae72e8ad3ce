// The split view's divider, composed image and difference map, on the CPU.
#include "compose/split_image.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <string>

#include "base/error.h"
#include "image/draw.h"

namespace halfway::compose {

Columns dividerColumns(int width, int center) {
    return {std::clamp(center - kDividerWidth / 2, 0, width),
            std::clamp(center + kDividerWidth / 2, 0, width)};
}

std::uint8_t dividerShade(Columns divider, int x) {
    return x == divider.begin || x == divider.end - 1 ? 0 : 230;
}

void drawDivider(image::Image8& image, Columns divider) {
    for (int x = divider.begin; x < divider.end; ++x)
        image::fillRect(image, x, 0, x + 1, image.height, dividerShade(divider, x));
}

image::Image8 composeSplit(const image::Image8& left, const image::Image8& right, Columns divider) {
    if (left.width != right.width || left.height != right.height)
        throwIo("split: the two sides differ in size");
    image::Image8 out = right;
    for (int y = 0; y < left.height; ++y) {
        const std::size_t row = std::size_t(y) * left.width * 4;
        std::copy_n(&left.rgba[row], std::size_t(divider.begin) * 4, &out.rgba[row]);
    }
    drawDivider(out, divider);
    return out;
}

CodeDifference codeDifference(const image::Image8& left, const image::Image8& right) {
    if (left.width != right.width || left.height != right.height)
        throwIo("split: the two sides differ in size");
    CodeDifference d{left.width, left.height,
                     std::vector<std::uint8_t>(std::size_t(left.width) * left.height), 0};
    for (std::size_t p = 0; p < d.codes.size(); ++p) {
        int worst = 0;
        for (int c = 0; c < 3; ++c)
            worst =
                std::max(worst, std::abs(int(left.rgba[p * 4 + c]) - int(right.rgba[p * 4 + c])));
        d.codes[p] = std::uint8_t(worst);
        d.max = std::max(d.max, worst);
    }
    return d;
}

image::Image8 differenceMap(const CodeDifference& difference) {
    const int w = difference.width, h = difference.height;
    image::Image8 map{w, h + kScaleBarHeight,
                      std::vector<std::uint8_t>(std::size_t(w) * (h + kScaleBarHeight) * 4)};
    for (std::size_t p = 0; p < difference.codes.size(); ++p) {
        const auto color = image::heatColor(difference.codes[p], difference.max);
        std::copy(color.begin(), color.end(), &map.rgba[p * 4]);
        map.rgba[p * 4 + 3] = 255;
    }
    drawScaleBar(map, 0, w, h, difference.max);
    return map;
}

void drawScaleBar(image::Image8& image, int x0, int x1, int y, int max) {
    image::fillRect(image, x0, y, x1, y + kScaleBarHeight, 24);
    constexpr int kPad = 8, kTextTop = (kScaleBarHeight - 18) / 2;
    const std::string low = "0", high = std::to_string(max) + (max == 1 ? " code" : " codes");
    int begin = x0 + kPad + image::textWidth(low) + kPad,
        end = x1 - kPad - image::textWidth(high) - kPad;
    if (end - begin < 16) { // too narrow for the labels: the bar alone
        begin = x0;
        end = x1;
    } else {
        image::drawText(image, x0 + kPad, y + kTextTop, begin, low);
        image::drawText(image, end + kPad, y + kTextTop, x1, high);
    }
    for (int x = begin; x < end; ++x) {
        const int d = int(std::lround(double(max) * (x - begin) / std::max(1, end - begin - 1)));
        const auto color = image::heatColor(d, max);
        for (int row = y + 8; row < y + kScaleBarHeight - 8; ++row)
            std::copy(color.begin(), color.end(),
                      &image.rgba[(std::size_t(row) * image.width + x) * 4]);
    }
}

} // namespace halfway::compose
