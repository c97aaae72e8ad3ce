// The bench's Pareto fronts (src/app/bench/results.cpp): rows compete only with rows that aim at
// the same image, an approximation counting as what it approximates.
#include <gtest/gtest.h>

#include "app/bench/results.h"

namespace halfway::app::bench {
namespace {

using scene::GammaMode;
using scene::TextureDecode;
using scene::Transfer;

Row row(scene::ResolvedOutput output, double ms, double mean, int max,
        TextureDecode decode = TextureDecode::Hardware) {
    Row r;
    r.scene = "gamma_correction";
    r.config.output = output;
    r.config.decode = decode;
    r.config.size = {1920, 1080};
    r.lightCount = 4;
    r.gpu.median = ms;
    r.figures.codeMean = mean;
    r.figures.codeMax = max;
    return r;
}

TEST(BenchPareto, ApproximationsCompeteWithWhatTheyApproximate) {
    std::vector<Row> rows = {
        row({.gamma = GammaMode::Off}, 12.4, 0, 0),                                        // 0
        row({.gamma = GammaMode::Srgb}, 12.8, 0.089, 1),                                   // 1
        row({.gamma = GammaMode::Shader}, 14.6, 0, 1),                                     // 2
        row({.gamma = GammaMode::Shader, .transfer = Transfer::SrgbNear}, 13.5, 0.001, 1), // 3
        row({.gamma = GammaMode::Shader, .transfer = Transfer::SrgbPoly}, 13.5, 0.06, 1),  // 4
        row({.gamma = GammaMode::Srgb}, 11.9, 0.18, 4, TextureDecode::AfterFilter),        // 5
        row({.gamma = GammaMode::Srgb}, 11.7, 0.001, 1, TextureDecode::None),              // 6
        row({.gamma = GammaMode::Shader, .transfer = Transfer::Power, .gammaValue = 2.2}, 14.0, 0,
            1), // 7
    };
    markPareto(rows);
    // off is exact to an image of its own: on its front, and it dominates no sRGB row.
    EXPECT_TRUE(rows[0].pareto);
    EXPECT_TRUE(rows[1].pareto);
    EXPECT_TRUE(rows[2].pareto);
    EXPECT_TRUE(rows[3].pareto);  // faster than the exact shader curve, more exact than srgb
    EXPECT_FALSE(rows[4].pareto); // as fast as srgb-near, less exact
    EXPECT_TRUE(rows[5].pareto);  // after-filter: the fastest way to the hardware decode's image
    EXPECT_TRUE(rows[6].pareto);  // decode none aims at another image: it dominates nothing
    EXPECT_TRUE(rows[7].pareto);  // power 2.2 is a different curve
    EXPECT_EQ(rows[5].target, rows[1].target);
    EXPECT_NE(rows[6].target, rows[1].target);
    EXPECT_EQ(rows[3].target, rows[2].target);
    EXPECT_NE(rows[7].target, rows[2].target);
    EXPECT_NE(rows[0].target, rows[1].target);
}

TEST(BenchPareto, OtherSizesAndLightCountsAreOtherImages) {
    std::vector<Row> rows = {row({.gamma = GammaMode::Srgb}, 12.8, 0.089, 1),
                             row({.gamma = GammaMode::Srgb}, 4.5, 0.089, 1),
                             row({.gamma = GammaMode::Srgb}, 4.0, 0.03, 1)};
    rows[1].config.size = {1280, 720};
    rows[2].lightCount = 1;
    markPareto(rows);
    EXPECT_TRUE(rows[0].pareto && rows[1].pareto && rows[2].pareto);
}

} // namespace
} // namespace halfway::app::bench
