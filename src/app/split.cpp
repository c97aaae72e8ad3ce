// Split view: the sides of --split parsed as render options, the composed image, the heat map.
#include "app/split.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <sstream>

#include "app/gallery_sheet.h"
#include "app/window/controls.h"
#include "base/error.h"

namespace halfway::app {
namespace {

std::string optionList() {
    std::string list;
    for (const char* name : kSplitOptions)
        list += std::string(list.empty() ? "" : ", ") + name;
    return list;
}

} // namespace

RenderOptions splitSideOptions(const RenderOptions& base, const std::string& spec,
                               const std::string& side) {
    const std::string where = "--split " + side + " side \"" + spec + "\"";
    if (spec.empty()) throwInput(where + ": empty (give NAME=VALUE,..., e.g. gamma=srgb)");
    // The side becomes `--NAME VALUE ...` for the very options `render` registers, so that a
    // side means what the same options mean on the command line.
    std::vector<std::string> args;
    std::stringstream in(spec);
    std::string item;
    while (std::getline(in, item, ',')) {
        const auto eq = item.find('=');
        if (eq == std::string::npos || eq == 0 || eq + 1 == item.size())
            throwInput(where + ": \"" + item + "\" is not NAME=VALUE (e.g. gamma=srgb)");
        const std::string name = item.substr(0, eq);
        if (std::find(kSplitOptions.begin(), kSplitOptions.end(), name) == kSplitOptions.end())
            throwInput(where + ": \"" + name + "\" is not an option a side can set (" +
                       optionList() + ")");
        args.push_back("--" + name);
        args.push_back(item.substr(eq + 1));
    }
    RenderOptions options = base; // CLI11 leaves what a side does not name as it is
    CLI::App parser;
    addRenderOptions(parser, options);
    std::reverse(args.begin(), args.end()); // CLI11 takes a vector last argument first
    try {
        parser.parse(args);
    } catch (const CLI::ParseError& e) {
        throwInput(where + ": " + e.what());
    }
    return options;
}

SplitSides prepareSplit(const std::string& sceneFile, const RenderOptions& base,
                        const std::vector<std::string>& specs) {
    if (specs.size() != 2)
        throwInput("--split: give two sides, LEFT RIGHT (e.g. --split specular=phong "
                   "specular=blinn-phong)");
    SplitSides sides;
    const char* names[2] = {"left", "right"};
    for (int i = 0; i < 2; ++i)
        sides.options[i] = splitSideOptions(base, specs[i], names[i]);
    // The command line's own options and the scene first, so that their errors are not blamed
    // on a side.
    prepare(sceneFile, base);
    for (int i = 0; i < 2; ++i) {
        try {
            sides.prepared[i] = prepare(sceneFile, sides.options[i]);
        } catch (const Error& e) {
            if (e.code() != ExitCode::BadInput) throw;
            throwInput("--split " + std::string(names[i]) + " side \"" + specs[i] +
                       "\": " + e.what());
        }
    }
    return sides;
}

std::string describeSide(const Prepared& side) {
    std::ostringstream t;
    if (!side.scene.objects.empty()) {
        const auto& s = side.scene.objects.front().material.specular;
        t << scene::label(s.model) << " " << s.shininess << ", ";
    }
    const auto& out = side.output;
    t << scene::label(out.gamma);
    if (scene::implies(out.gamma).shaderEncodes || scene::implies(out.gamma).computePass)
        t << " " << scene::name(out.transfer);
    t << ", " << scene::label(out.textureDecode) << ", " << scene::label(side.scene.attenuation);
    if (out.view != scene::View::Final) t << ", " << scene::label(out.view);
    if (side.shader != scene::ShaderKind::Specialized) t << ", " << scene::name(side.shader);
    return t.str();
}

Columns dividerColumns(int width, int center) {
    return {std::clamp(center - kDividerWidth / 2, 0, width),
            std::clamp(center + kDividerWidth / 2, 0, width)};
}

void drawDivider(image::Image8& image, Columns divider) {
    for (int x = divider.begin; x < divider.end; ++x) {
        const bool edge = x == divider.begin || x == divider.end - 1;
        fillRect(image, x, 0, x + 1, image.height, edge ? 0 : 230);
    }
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

std::array<std::uint8_t, 3> heatColor(int d, int max) {
    if (d <= 0 || max <= 0) return {0, 0, 0};
    // Any difference at all is visibly not black: the scale starts at a dark blue.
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

image::Image8 differenceMap(const CodeDifference& difference) {
    const int w = difference.width, h = difference.height;
    image::Image8 map{w, h + kScaleBarHeight,
                      std::vector<std::uint8_t>(std::size_t(w) * (h + kScaleBarHeight) * 4)};
    for (std::size_t p = 0; p < difference.codes.size(); ++p) {
        const auto color = heatColor(difference.codes[p], difference.max);
        std::copy(color.begin(), color.end(), &map.rgba[p * 4]);
        map.rgba[p * 4 + 3] = 255;
    }
    drawScaleBar(map, 0, w, h, difference.max);
    return map;
}

void drawScaleBar(image::Image8& image, int x0, int x1, int y, int max) {
    fillRect(image, x0, y, x1, y + kScaleBarHeight, 24);
    constexpr int kPad = 8, kTextTop = (kScaleBarHeight - 18) / 2;
    const std::string low = "0", high = std::to_string(max) + (max == 1 ? " code" : " codes");
    int begin = x0 + kPad + textWidth(low) + kPad, end = x1 - kPad - textWidth(high) - kPad;
    if (end - begin < 16) { // too narrow for the labels: the bar alone
        begin = x0;
        end = x1;
    } else {
        drawText(image, x0 + kPad, y + kTextTop, begin, low);
        drawText(image, end + kPad, y + kTextTop, x1, high);
    }
    for (int x = begin; x < end; ++x) {
        const int d = int(std::lround(double(max) * (x - begin) / std::max(1, end - begin - 1)));
        const auto color = heatColor(d, max);
        for (int row = y + 8; row < y + kScaleBarHeight - 8; ++row)
            std::copy(color.begin(), color.end(),
                      &image.rgba[(std::size_t(row) * image.width + x) * 4]);
    }
}

} // namespace halfway::app
