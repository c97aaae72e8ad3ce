// `halfway render --split LEFT RIGHT`: each half is exactly what its side renders alone, the
// difference map is zero exactly where the sides agree, and a bad side is a one-line usage error.
#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <string>

#include <gtest/gtest.h>

#include "image/image.h"
#include "run_halfway.h"

namespace {

namespace fs = std::filesystem;

using halfway::image::Image8;
using halfway::test::Outcome;

constexpr int kWidth = 128, kHeight = 72;
const std::string kSize =
    " --width " + std::to_string(kWidth) + " --height " + std::to_string(kHeight);

std::string seedScene(const std::string& name) {
    return std::string(HALFWAY_SOURCE) + "/scenes/" + name;
}

// "specular=phong,shininess=1" → " --specular phong --shininess 1"
std::string asOptions(const std::string& spec) {
    std::string options;
    std::size_t start = 0;
    while (start < spec.size()) {
        std::size_t end = spec.find(',', start);
        if (end == std::string::npos) end = spec.size();
        std::string item = spec.substr(start, end - start);
        options += " --" + item.replace(item.find('='), 1, " ");
        start = end + 1;
    }
    return options;
}

int pixelDifference(const Image8& a, const Image8& b, int x, int y) {
    int worst = 0;
    for (int c = 0; c < 3; ++c) {
        std::size_t i = (std::size_t(y) * a.width + x) * 4 + c;
        worst = std::max(worst, std::abs(int(a.rgba[i]) - int(b.rgba[i])));
    }
    return worst;
}

class SplitTest : public halfway::test::ScratchTest {
  protected:
    std::string file(const std::string& name) const { return (dir_ / name).string(); }
    Image8 render(const std::string& scene, const std::string& options, const std::string& name) {
        Outcome run =
            halfway::test::runHalfway("render " + scene + kSize + options + " --png " + file(name));
        EXPECT_EQ(run.code, 0) << options << ": " << run.err; // 1 on any validation message
        return run.code == 0 ? halfway::image::readPng(file(name)) : Image8{};
    }
    // A usage error (exit 2) of one line that names every word given, and no output left.
    void expectRefused(const std::string& args, std::initializer_list<std::string> words) {
        Outcome run = halfway::test::runHalfway("render " + seedScene("advanced_lighting.json") +
                                                kSize + " --png " + file("split.png") + " " + args);
        EXPECT_EQ(run.code, 2) << run.err;
        EXPECT_EQ(run.err.rfind("halfway: ", 0), 0u) << run.err;
        EXPECT_EQ(std::count(run.err.begin(), run.err.end(), '\n'), 1) << run.err;
        for (const auto& word : words)
            EXPECT_NE(run.err.find(word), std::string::npos)
                << "message lacks \"" << word << "\": " << run.err;
        EXPECT_TRUE(fs::is_empty(dir_)) << "an output was left behind";
    }
};

struct Pair {
    const char* name;
    const char* scene;
    const char* left;
    const char* right;
};

class SplitHalvesTest : public SplitTest, public ::testing::WithParamInterface<Pair> {};

// The left columns of the split image are the left side's own render, the right columns the
// right side's, code for code; only the columns within 4 of the middle (the divider's, at most
// 8 wide) may differ from both.
TEST_P(SplitHalvesTest, EachHalfEqualsItsSideRenderedAlone) {
    const Pair& pair = GetParam();
    const std::string scene = seedScene(pair.scene);
    const Image8 left = render(scene, asOptions(pair.left), "left.png");
    const Image8 right = render(scene, asOptions(pair.right), "right.png");
    const Image8 split = render(scene,
                                std::string(" --split ") + pair.left + " " + pair.right +
                                    " --diff " + file("diff.png"),
                                "split.png");
    ASSERT_FALSE(HasFailure());
    ASSERT_EQ(split.width, kWidth);
    ASSERT_EQ(split.height, kHeight);
    long differing = 0; // the sides must differ, or the test would prove nothing
    long leftOff = 0, rightOff = 0;
    for (int y = 0; y < kHeight; ++y)
        for (int x = 0; x < kWidth; ++x) {
            differing += pixelDifference(left, right, x, y) > 0;
            if (x < kWidth / 2 - 4) leftOff += pixelDifference(split, left, x, y) > 0;
            if (x >= kWidth / 2 + 4) rightOff += pixelDifference(split, right, x, y) > 0;
        }
    EXPECT_GT(differing, 0) << pair.left << " and " << pair.right << " render the same image";
    EXPECT_EQ(leftOff, 0) << "left half pixels that are not " << pair.left << "'s";
    EXPECT_EQ(rightOff, 0) << "right half pixels that are not " << pair.right << "'s";

    // The heat map is black exactly where the two renders have the same codes.
    const Image8 diff = halfway::image::readPng(file("diff.png"));
    ASSERT_EQ(diff.width, kWidth);
    ASSERT_GT(diff.height, kHeight); // the scale bar under the map
    long wrong = 0;
    for (int y = 0; y < kHeight; ++y)
        for (int x = 0; x < kWidth; ++x) {
            const std::size_t i = (std::size_t(y) * kWidth + x) * 4;
            const bool black = diff.rgba[i] == 0 && diff.rgba[i + 1] == 0 && diff.rgba[i + 2] == 0;
            wrong += black != (pixelDifference(left, right, x, y) == 0);
        }
    EXPECT_EQ(wrong, 0) << "heat-map pixels black where the sides differ, or not where they agree";
}

INSTANTIATE_TEST_SUITE_P(
    Pairs, SplitHalvesTest,
    ::testing::Values(Pair{"PhongBlinnExponent1", "advanced_lighting.json",
                           "specular=phong,shininess=1", "specular=blinn-phong,shininess=1"},
                      Pair{"GammaOffSrgb", "advanced_lighting.json", "gamma=off", "gamma=srgb"},
                      Pair{"SrgbCompute", "gamma_correction.json", "gamma=srgb", "gamma=compute"},
                      Pair{"DecodeHardwareNone", "gamma_correction.json", "texture-decode=hardware",
                           "texture-decode=none"},
                      Pair{"InverseInverseSquare", "gamma_correction.json", "attenuation=inverse",
                           "attenuation=inverse-square"}),
    [](const ::testing::TestParamInfo<Pair>& info) { return std::string(info.param.name); });

// Identical sides: the map is all black and its scale ends at 0.
TEST_F(SplitTest, DiffOfIdenticalSidesIsZero) {
    Outcome run =
        halfway::test::runHalfway("render " + seedScene("gamma_correction.json") + kSize +
                                  " --split gamma=srgb gamma=srgb --diff " + file("diff.png"));
    ASSERT_EQ(run.code, 0) << run.err;
    EXPECT_FALSE(fs::exists(file("split.png")));
    const Image8 diff = halfway::image::readPng(file("diff.png"));
    ASSERT_EQ(diff.width, kWidth);
    long nonBlack = 0;
    for (int y = 0; y < kHeight; ++y)
        for (int x = 0; x < kWidth; ++x) {
            const std::size_t i = (std::size_t(y) * kWidth + x) * 4;
            nonBlack += diff.rgba[i] != 0 || diff.rgba[i + 1] != 0 || diff.rgba[i + 2] != 0;
        }
    EXPECT_EQ(nonBlack, 0);
}

TEST_F(SplitTest, BadSidesAreUsageErrors) {
    expectRefused("--split gamma=sometimes gamma=srgb", {"--split left", "--gamma", "sometimes"});
    expectRefused("--split gamma=srgb colour=red", {"--split right", "colour"});
    expectRefused("--split gamma=srgb specular", {"--split right", "specular", "NAME=VALUE"});
    expectRefused("--split gamma=srgb width=64", {"--split right", "width"});
    expectRefused("--split specular=phong shininess=x", {"--split right", "--shininess", "x"});
    expectRefused("--split gamma=off,shininess=-1 gamma=srgb", {"--split left", "--shininess"});
    expectRefused("--diff " + file("diff.png"), {"--diff", "--split"});
    expectRefused("--split gamma=off gamma=srgb --diff " + file("diff.txt"), {"--diff", ".png"});
    expectRefused("--split gamma=off gamma=srgb --timing", {"--split", "--timing"});
}

} // namespace
