// `halfway compare` as a user meets it: exit 0 within the tolerances, 4 over them, and the
// --report JSON and --diff heat map it writes.
#include <algorithm>
#include <array>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "image/draw.h"
#include "image/image.h"
#include "run_halfway.h"

namespace {

namespace fs = std::filesystem;

class CompareCliTest : public halfway::test::ScratchTest {
  protected:
    // The exit code of `halfway compare SCENE ARGS` (lavapipe and validation from ctest's
    // environment), at a small size so that the suite stays quick; stdout kept in out_.
    int compare(const std::string& scene, const std::string& args) {
        const halfway::test::Outcome run =
            halfway::test::runHalfway("compare " + std::string(HALFWAY_SOURCE) + "/scenes/" +
                                      scene + " --width 160 --height 90 " + args);
        out_ = run.out + run.err;
        return run.code;
    }
    std::string out_;
};

TEST_F(CompareCliTest, SeedSceneIsWithinTheTolerances) {
    EXPECT_EQ(compare("advanced_lighting.json", ""), 0) << out_;
    EXPECT_NE(out_.find("within the tolerances"), std::string::npos) << out_;
    EXPECT_NE(out_.find("PSNR"), std::string::npos) << out_;
}

// gamma_correction.json's error is small but not zero (the sRGB attachment, the filtering).
TEST_F(CompareCliTest, TinyToleranceExitsFour) {
    EXPECT_EQ(compare("gamma_correction.json", "--tolerance-p999 1e-12"), 4) << out_;
    EXPECT_NE(out_.find("OVER the tolerances"), std::string::npos) << out_;
}

TEST_F(CompareCliTest, ReportHasTheFigures) {
    const fs::path report = dir_ / "report.json";
    ASSERT_EQ(compare("gamma_correction.json", "--report " + report.string()), 0) << out_;
    std::ifstream in(report);
    const nlohmann::json json = nlohmann::json::parse(in);
    for (const char* key :
         {"relative_max", "relative_p999", "code_max", "code_mean", "share_over_one_code", "psnr",
          "non_finite", "worst", "compared", "excluded", "tolerances", "within"})
        EXPECT_TRUE(json.contains(key)) << key;
    EXPECT_EQ(json["relative_max"].size(), 3u);
    EXPECT_EQ(json["non_finite"], 0);
    EXPECT_TRUE(json["within"].get<bool>());
    // A textured scene with hardware decode: the decode's own error, reported apart.
    ASSERT_TRUE(json["texture_decode_error"].is_object());
    EXPECT_GT(json["texture_decode_error"]["relative_max"].get<double>(), 0);
    for (const auto& entry : fs::directory_iterator(dir_))
        EXPECT_NE(entry.path().filename().string()[0], '.') << "temporary left: " << entry.path();
}

TEST_F(CompareCliTest, DiffWritesAHeatMap) {
    const fs::path diff = dir_ / "diff.png";
    ASSERT_EQ(compare("gamma_correction.json", "--diff " + diff.string()), 0) << out_;
    const halfway::image::Image8 map = halfway::image::readPng(diff);
    EXPECT_EQ(map.width, 160);
    EXPECT_EQ(map.height, 90);
    // Every pixel is an edge's grey or the heat maps' colour of 0, 1, 2 or 3 codes.
    std::vector<std::array<std::uint8_t, 3>> palette = {{90, 90, 90}};
    for (int d = 0; d <= 3; ++d)
        palette.push_back(halfway::image::heatColor(d, 3));
    long other = 0, black = 0;
    for (std::size_t p = 0; p + 3 < map.rgba.size(); p += 4) {
        const std::array<std::uint8_t, 3> c = {map.rgba[p], map.rgba[p + 1], map.rgba[p + 2]};
        other += std::find(palette.begin(), palette.end(), c) == palette.end();
        black += c == palette[1];
    }
    EXPECT_EQ(other, 0);
    EXPECT_GT(black, 160 * 90 / 2); // within the tolerances: most pixels have no error at all
}

} // namespace
