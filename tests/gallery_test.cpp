// `halfway gallery` end to end on lavapipe: every sheet at its size, index.md listing them, the
// measured Blinn-Phong/Phong exponent ratios and the banding counts.
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <unistd.h>

#include "image/image.h"

namespace {

namespace fs = std::filesystem;

std::string slurp(const fs::path& p) {
    std::ifstream in(p);
    return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

struct Run {
    int code = -1;
    std::string out, err;
    fs::path sheets;
};

// Runs `halfway gallery --out DIR/sheets` with the streams captured in DIR.
Run runGallery(const fs::path& dir) {
    std::string command = std::string(HALFWAY_BINARY) + " gallery --verbose --out " +
                          (dir / "sheets").string() + " >" + (dir / "stdout.txt").string() + " 2>" +
                          (dir / "stderr.txt").string();
    int status = std::system(command.c_str());
    return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, slurp(dir / "stdout.txt"),
            slurp(dir / "stderr.txt"), dir / "sheets"};
}

struct Expected {
    const char* file;
    int width, height; // the tiles' grid: 640×360 tiles, the ramp's 1280×160
};
const Expected kSheets[] = {{"phong_vs_blinn_cutoff.png", 1280, 1080},
                            {"exponent_match.png", 2560, 2160},
                            {"attenuation_gamma.png", 1280, 720},
                            {"texture_decode.png", 1280, 720},
                            {"encode_twice.png", 1280, 360},
                            {"display_curves.png", 1280, 720},
                            {"banding.png", 1280, 800},
                            {"linear_maps.png", 1280, 720}};

void expectProgress(const Run& run) {
    for (int i = 1; i <= 8; ++i)
        EXPECT_NE(run.err.find("halfway: gallery: " + std::to_string(i) + "/8 "), std::string::npos)
            << run.err;
    EXPECT_EQ(run.err.find("validation"), std::string::npos) << run.err;
}

void expectSheets(const Run& run) {
    for (const Expected& sheet : kSheets) {
        SCOPED_TRACE(sheet.file);
        halfway::image::Image8 image = halfway::image::readPng(run.sheets / sheet.file);
        EXPECT_EQ(image.width, sheet.width);
        EXPECT_EQ(image.height, sheet.height);
    }
    // Atomic writes leave no temporary file behind.
    for (const auto& entry : fs::directory_iterator(run.sheets))
        EXPECT_NE(entry.path().filename().string()[0], '.') << entry.path();
}

void expectIndex(const Run& run) {
    std::string index = slurp(run.sheets / "index.md");
    for (const Expected& sheet : kSheets)
        EXPECT_NE(index.find(std::string("](") + sheet.file + ")"), std::string::npos)
            << sheet.file << " not in index.md";
    EXPECT_NE(index.find("ratio"), std::string::npos);
    EXPECT_NE(index.find("codes"), std::string::npos);
}

// The lecture: a Blinn-Phong exponent 2-4 times Phong's gives a similar highlight. Seen from
// above, halfway measures about 4 (the near-normal cos(t/2)^4p ~ cos(t)^p); from the lecture's
// own grazing camera the least-squares match is below Phong's exponent (about 0.7: Blinn-Phong's
// highlight is a narrow streak there). Both are asserted as measured, within the search's
// [1/8, 8].
void expectRatios(const Run& run) {
    std::regex line(
        R"(exponent_match: (lecture|overhead) view: phong (\d+) ~ blinn-phong ([\d.]+) \(ratio ([\d.]+)\))");
    int count = 0;
    for (std::sregex_iterator m(run.out.begin(), run.out.end(), line), end; m != end; ++m) {
        double ratio = std::stod((*m)[4]);
        std::printf("%s view, phong %s: blinn-phong %s, ratio %.2f\n", (*m)[1].str().c_str(),
                    (*m)[2].str().c_str(), (*m)[3].str().c_str(), ratio);
        if ((*m)[1] == "overhead") {
            EXPECT_GE(ratio, 1.5) << m->str();
            EXPECT_LE(ratio, 6.0) << m->str();
        } else {
            EXPECT_GE(ratio, 0.4) << m->str();
            EXPECT_LE(ratio, 1.2) << m->str();
        }
        ++count;
    }
    EXPECT_EQ(count, 10) << run.out;
}

// A normal map decoded as sRGB leans every normal away from the right one (its 2c - 1 pulled
// towards -1), and a decoded specular map is darker: both measured over the map's texels.
void expectLinearMaps(const Run& run) {
    std::smatch m;
    ASSERT_TRUE(std::regex_search(
        run.out, m,
        std::regex(
            R"(linear_maps: normals tilted ([\d.]+) degrees on average, specular map ([\d.]+)% lower)")))
        << run.out;
    std::printf("%s\n", m.str().c_str());
    EXPECT_GT(std::stod(m[1]), 5.0);
    EXPECT_GT(std::stod(m[2]), 10.0);
    EXPECT_LT(std::stod(m[2]), 100.0);
}

// Linear 8-bit storage leaves the darkest tenth about 26 codes; an encode from half floats
// gives it several times more.
void expectBanding(const Run& run) {
    std::regex line(R"(banding: (.+): (\d+) codes below linear 0.1)");
    std::map<std::string, int> codes;
    for (std::sregex_iterator m(run.out.begin(), run.out.end(), line), end; m != end; ++m) {
        codes[(*m)[1]] = std::stoi((*m)[2]);
        std::printf("%s: %s dark codes\n", (*m)[1].str().c_str(), (*m)[2].str().c_str());
    }
    ASSERT_EQ(codes.size(), 5u) << run.out;
    int rgba8 = codes.at("compute, sRGB from rgba8"),
        rgba16f = codes.at("compute, sRGB from rgba16f");
    EXPECT_LT(rgba8, rgba16f);
    EXPECT_LE(rgba8, 27); // round(255 * 0.1) + 1 levels at most
    EXPECT_LE(codes.at("off"), 27);
    EXPECT_GT(codes.at("srgb framebuffer"), 2 * codes.at("off"));
}

// Every tile of a scene renders over one set of scene resources: the gallery's scenes hold two
// textures (the wood floor, the banding ramp), each uploaded once per decode it is rendered
// with (hardware, and shader, which `none` shares), and linear_maps' two maps, once per map
// decode; eight uploads however many tiles use them. The wood at hardware decode is uploaded
// once by each scene that holds it (gamma_correction and linear_maps: the resources are a
// scene's). No pipeline variant is compiled twice.
void expectResourcesBuiltOnce(const Run& run) {
    std::map<std::string, int> uploads, compiles;
    std::istringstream lines(run.err);
    for (std::string line; std::getline(lines, line);) {
        if (line.find(" uploaded: ") != std::string::npos) ++uploads[line];
        if (line.find("pipeline compiled: ") != std::string::npos) ++compiles[line];
    }
    EXPECT_EQ(uploads.size(), 8u) << run.err;
    for (const auto& [line, count] : uploads)
        EXPECT_EQ(count,
                  line.find("builtin wood as R8G8B8A8Srgb for decode hardware") != std::string::npos
                      ? 2
                      : 1)
            << line;
    EXPECT_GT(compiles.size(), 10u) << run.err;
    for (const auto& [line, count] : compiles)
        EXPECT_EQ(count, 1) << line;
}

// One test: the gallery is about a hundred renders, too many to repeat per check (ctest runs
// each TEST in a process of its own).
TEST(GalleryTest, RendersTheLecturesComparisons) {
    fs::path dir =
        fs::temp_directory_path() / ("halfway_gallery_test_" + std::to_string(::getpid()));
    fs::remove_all(dir);
    fs::create_directories(dir);
    auto run = runGallery(dir);
    ASSERT_EQ(run.code, 0) << run.err;
    expectProgress(run);
    expectSheets(run);
    expectIndex(run);
    expectRatios(run);
    expectBanding(run);
    expectLinearMaps(run);
    expectResourcesBuiltOnce(run);
    fs::remove_all(dir);
}

} // namespace
