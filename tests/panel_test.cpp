// The window's panel under a private Xvfb: drawn over the frame inside one rectangle,
// never in --screenshot, hidden and shown by F1, rebuilt cleanly when the swapchain changes.
#include <sys/wait.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "image/image.h"
#include "xvfb.h"

namespace {

namespace fs = std::filesystem;
using halfway::image::Image8;

struct Outcome {
    int code = -1;
    std::string err, out;
};

std::string scene(const std::string& name) {
    return std::string(HALFWAY_TEST_SOURCE_DIR) + "/scenes/" + name;
}

// Large enough for the panel's column to leave most of the frame to the scene.
const char* kSize = " --width 960 --height 540";

class PanelTest : public ::testing::Test {
  protected:
    static void SetUpTestSuite() { xvfb_ = new halfway::test::Xvfb; }
    static void TearDownTestSuite() {
        delete xvfb_;
        xvfb_ = nullptr;
    }
    void SetUp() override {
        ASSERT_FALSE(xvfb_->display().empty()) << "Xvfb did not start (Debian: xvfb)";
        const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
        std::string name = std::string(info->test_suite_name()) + "_" + info->name();
        std::replace(name.begin(), name.end(), '/', '_');
        dir_ = fs::temp_directory_path() / ("halfway_panel_" + name);
        fs::remove_all(dir_);
        fs::create_directories(dir_);
    }
    void TearDown() override {
        if (!HasFailure()) fs::remove_all(dir_);
    }

    // Runs `halfway ARGS` (lavapipe and validation come from the test environment).
    Outcome halfway(const std::string& args, const std::string& env = "") {
        const fs::path errFile = dir_ / "stderr.txt", outFile = dir_ / "stdout.txt";
        const std::string command = env + " " + HALFWAY_BINARY + " " + args + " >" +
                                    outFile.string() + " 2>" + errFile.string();
        const int status = std::system(command.c_str());
        auto read = [](const fs::path& path) {
            std::ifstream in(path);
            return std::string(std::istreambuf_iterator<char>(in),
                               std::istreambuf_iterator<char>());
        };
        return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, read(errFile), read(outFile)};
    }
    Outcome window(const std::string& args) {
        return halfway("window " + args, "DISPLAY=" + xvfb_->display());
    }
    // A window run that must succeed with the validation layer silent.
    void runClean(const std::string& args) {
        const Outcome w = window(args);
        ASSERT_EQ(w.code, 0) << w.err;
        EXPECT_EQ(w.err.find("validation"), std::string::npos) << w.err;
    }
    std::string file(const std::string& name) const { return (dir_ / name).string(); }
    Image8 png(const std::string& name) const { return halfway::image::readPng(file(name)); }

    static halfway::test::Xvfb* xvfb_;
    fs::path dir_;
};
halfway::test::Xvfb* PanelTest::xvfb_ = nullptr;

// The pixels where two images of one size differ in any code, and the smallest rectangle
// holding them all.
struct Changed {
    long pixels = 0;
    int x0 = 0, y0 = 0, x1 = 0, y1 = 0; // [x0, x1) x [y0, y1); empty when pixels == 0
    long area() const { return long(x1 - x0) * (y1 - y0); }
};
Changed changed(const Image8& a, const Image8& b) {
    Changed c{.x0 = a.width, .y0 = a.height};
    for (int y = 0; y < a.height; ++y)
        for (int x = 0; x < a.width; ++x) {
            const std::size_t i = (std::size_t(y) * a.width + x) * 4;
            if (!std::equal(&a.rgba[i], &a.rgba[i] + 3, &b.rgba[i])) {
                ++c.pixels;
                c.x0 = std::min(c.x0, x);
                c.y0 = std::min(c.y0, y);
                c.x1 = std::max(c.x1, x + 1);
                c.y1 = std::max(c.y1, y + 1);
            }
        }
    if (c.pixels == 0) c.x0 = c.y0 = 0;
    return c;
}

// The largest per-channel code difference between two images of one size.
int maxDifference(const Image8& a, const Image8& b) {
    int worst = 0;
    for (std::size_t i = 0; i < a.rgba.size(); ++i)
        if (i % 4 != 3) worst = std::max(worst, std::abs(int(a.rgba[i]) - int(b.rgba[i])));
    return worst;
}

// The panel is drawn: the frame with it differs from the frame without it in thousands of
// pixels, all inside one rectangle of at most half the window.
void expectPanelDrawn(const Image8& plain, const Image8& ui) {
    ASSERT_EQ(plain.width, ui.width);
    ASSERT_EQ(plain.height, ui.height);
    const Changed c = changed(plain, ui);
    EXPECT_GE(c.pixels, 2000);
    EXPECT_LE(c.area(), long(plain.width) * plain.height / 2)
        << "changed pixels span [" << c.x0 << ", " << c.x1 << ") x [" << c.y0 << ", " << c.y1
        << ")";
}

class PanelModeTest : public PanelTest, public ::testing::WithParamInterface<const char*> {};

// In each encoding (sRGB and UNORM swapchains, compute's copy into one): --screenshot-ui shows
// the panel, and --screenshot with the panel on is the frame without it: the same codes as with
// --ui off, and the headless render's within the window's 1 code (window_test).
TEST_P(PanelModeTest, ScreenshotUiHasThePanelAndScreenshotHasNot) {
    const std::string common = scene("gamma_correction.json") + kSize + " --gamma " + GetParam() +
                               " --frames 4 --no-vsync";
    runClean(common + " --screenshot " + file("plain.png") + " --screenshot-ui " + file("ui.png"));
    runClean(common + " --ui off --screenshot " + file("off.png"));
    const Outcome r = halfway("render " + scene("gamma_correction.json") + kSize + " --gamma " +
                              GetParam() + " --png " + file("render.png"));
    ASSERT_EQ(r.code, 0) << r.err;
    const Image8 plain = png("plain.png"), ui = png("ui.png"), off = png("off.png"),
                 render = png("render.png");
    ASSERT_EQ(plain.width, 960);
    expectPanelDrawn(plain, ui);
    EXPECT_EQ(changed(plain, off).pixels, 0);
    ASSERT_EQ(render.width, plain.width);
    EXPECT_LE(maxDifference(plain, render), 1);
}
INSTANTIATE_TEST_SUITE_P(Gamma, PanelModeTest,
                         ::testing::Values("off", "srgb", "shader", "compute"));

// F1 hides the panel (then the two screenshots are the same image); under --ui off it shows it.
TEST_F(PanelTest, F1TogglesThePanel) {
    const std::string common = scene("gamma_correction.json") + kSize + " --frames 4 --no-vsync";
    runClean(common + " --keys f1:1 --screenshot " + file("plain.png") + " --screenshot-ui " +
             file("ui.png"));
    EXPECT_EQ(changed(png("plain.png"), png("ui.png")).pixels, 0);
    runClean(common + " --ui off --screenshot " + file("offPlain.png") + " --screenshot-ui " +
             file("offUi.png"));
    EXPECT_EQ(changed(png("offPlain.png"), png("offUi.png")).pixels, 0);
    runClean(common + " --ui off --keys f1:1 --screenshot " + file("shownPlain.png") +
             " --screenshot-ui " + file("shownUi.png"));
    expectPanelDrawn(png("shownPlain.png"), png("shownUi.png"));
}

// G through every encoding and back to sRGB: the swapchain changes between sRGB and UNORM, so
// the overlay's render pass and ImGui's pipeline are rebuilt, with the validation layer silent;
// the keys reach the scene while the panel is shown (the last frame is srgb's again).
TEST_F(PanelTest, EncodingChangesRebuildTheOverlay) {
    runClean(scene("gamma_correction.json") + kSize +
             " --gamma srgb --keys g:1,g:2,g:3,g:4,g:5 --frames 7 --no-vsync --screenshot " +
             file("plain.png") + " --screenshot-ui " + file("ui.png"));
    const Outcome r = halfway("render " + scene("gamma_correction.json") + kSize +
                              " --gamma srgb --png " + file("render.png"));
    ASSERT_EQ(r.code, 0) << r.err;
    const Image8 plain = png("plain.png");
    expectPanelDrawn(plain, png("ui.png"));
    EXPECT_LE(maxDifference(plain, png("render.png")), 1);
}

// A resize recreates the swapchain at another extent: the overlay's framebuffers follow.
TEST_F(PanelTest, ResizeKeepsThePanel) {
    runClean(scene("gamma_correction.json") + kSize +
             " --resize-at 2:800x450 --frames 6 --no-vsync --screenshot " + file("plain.png") +
             " --screenshot-ui " + file("ui.png"));
    const Image8 plain = png("plain.png");
    EXPECT_EQ(plain.width, 800);
    EXPECT_EQ(plain.height, 450);
    expectPanelDrawn(plain, png("ui.png"));
}

// The split view draws into the same target: the panel goes over both halves' frame.
TEST_F(PanelTest, SplitViewHasThePanel) {
    runClean(scene("advanced_lighting.json") + kSize +
             " --split gamma=off gamma=srgb --frames 4 --no-vsync --screenshot " +
             file("plain.png") + " --screenshot-ui " + file("ui.png"));
    expectPanelDrawn(png("plain.png"), png("ui.png"));
}

// The panel's text as the last frame drew it (--test-panel-text: ImGui's log of its windows).
std::string panelText(const std::string& file) {
    std::ifstream in(file);
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// The maps' widgets are in the panel of a scene with maps only, showing the settings by their
// tables' names: the maps' own encoding before M, srgb after it; a scene without maps shows
// the other settings and no maps' widgets.
TEST_F(PanelTest, TheMapsWidgetsShowTheirSettings) {
    const std::string common = kSize + std::string(" --frames 4 --no-vsync --test-panel-text ");
    const std::string maps = std::string(HALFWAY_TEST_SOURCE_DIR) + "/tests/data/wood_maps.json";
    runClean(maps + common + file("own.txt"));
    runClean(maps + common + file("m.txt") + " --keys m:1");
    runClean(scene("gamma_correction.json") + common + file("none.txt"));
    const std::string own = panelText(file("own.txt")), m = panelText(file("m.txt")),
                      none = panelText(file("none.txt"));
    EXPECT_NE(own.find("\n{ on } maps\n"), std::string::npos) << own;
    EXPECT_NE(own.find("\n{ each map's encoding } map decode\n"), std::string::npos) << own;
    EXPECT_NE(m.find("\n{ srgb } map decode\n"), std::string::npos) << m;
    EXPECT_NE(none.find("\n{ final } view\n"), std::string::npos) << none;
    EXPECT_EQ(none.find(" maps\n"), std::string::npos) << none;
    EXPECT_EQ(none.find("map decode"), std::string::npos) << none;
}

// With --exercise, the case the window shows is marked: the lecture's at the start, the
// exponent-8 one once [ has halved blinn-phong's 32 twice.
TEST_F(PanelTest, TheExerciseMarksTheCaseOnScreen) {
    const std::string solution =
        std::string(HALFWAY_TEST_SOURCE_DIR) + "/tests/data/exercises/blinn-phong.fs";
    const std::string common = kSize + std::string(" --exercise blinn-phong --fragment ") +
                               solution + " --frames 6 --no-vsync --test-panel-text ";
    runClean(common + file("start.txt"));
    runClean(common + file("halved.txt") + " --keys [:1,[:2");
    const std::string start = panelText(file("start.txt")), halved = panelText(file("halved.txt"));
    // The one line marked.
    const auto marked = [](const std::string& text) {
        std::istringstream lines(text);
        std::vector<std::string> found;
        for (std::string line; std::getline(lines, line);)
            if (line.find("(on screen)") != std::string::npos) found.push_back(line);
        return found;
    };
    EXPECT_NE(start.find("exercise blinn-phong: PASS"), std::string::npos) << start;
    ASSERT_EQ(marked(start).size(), 1u) << start;
    EXPECT_EQ(marked(start)[0].rfind("lecture: pass", 0), 0u) << start;
    ASSERT_EQ(marked(halved).size(), 1u) << halved;
    EXPECT_EQ(marked(halved)[0].rfind("exponent-8: pass", 0), 0u) << halved;
}

TEST_F(PanelTest, BadUiValueIsUsageError) {
    const Outcome w = window("--ui maybe --frames 1");
    EXPECT_EQ(w.code, 2) << w.err;
    EXPECT_NE(w.err.find("--ui"), std::string::npos) << w.err;
}

TEST_F(PanelTest, ScreenshotUiIsAPng) {
    const Outcome w = window("--frames 1 --screenshot-ui " + file("shot.exr"));
    EXPECT_EQ(w.code, 2) << w.err;
    EXPECT_NE(w.err.find("--screenshot-ui"), std::string::npos) << w.err;
    EXPECT_FALSE(fs::exists(file("shot.exr")));
}

} // namespace

namespace {

// The last line of `out` that holds a JSON object.
nlohmann::json lastJson(const std::string& out) {
    const std::size_t start = out.rfind("\n{", out.size() - 2);
    return nlohmann::json::parse(out.substr(start == std::string::npos ? 0 : start + 1));
}

} // namespace

// The window's probe is `halfway probe`'s: the pinned pixel's numbers in the exit line equal
// the command's for the same scene, size and settings, and the device code (read from the
// screenshot, before the panel) equals the command's device code. At Phong 1 on the lecture's
// floor the pixel lies in the cut-off region.
TEST_F(PanelTest, TheWindowsProbeIsTheCommandsProbe) {
    const std::string settings =
        scene("advanced_lighting.json") + kSize + " --specular phong --shininess 1 --gamma srgb";
    const Outcome w = window(settings + " --probe 480,300 --frames 3 --no-vsync --screenshot " +
                             file("probe.png"));
    ASSERT_EQ(w.code, 0) << w.err;
    const nlohmann::json line = lastJson(w.out);
    ASSERT_TRUE(line.contains("probe")) << w.out;
    const nlohmann::json& fromWindow = line["probe"];
    const Outcome cli = halfway("probe " + settings + " --pixel 480,300 --json");
    ASSERT_EQ(cli.code, 0) << cli.err;
    const nlohmann::json fromCli = nlohmann::json::parse(cli.out);
    for (const char* key :
         {"pixel", "object", "position", "normal", "view", "lights", "radiance", "code"})
        EXPECT_EQ(fromWindow[key], fromCli[key]) << key;
    EXPECT_EQ(fromWindow["device"]["code"], fromCli["device"]["code"]);
    bool cutOff = false;
    for (const auto& light : fromCli["lights"])
        cutOff = cutOff || light["cut_off"].get<bool>();
    EXPECT_TRUE(cutOff) << fromCli.dump();
    // Outside the window's image: a usage error naming --probe.
    const Outcome outside = window(settings + " --probe 960,0 --frames 1");
    EXPECT_EQ(outside.code, 2);
    EXPECT_NE(outside.err.find("--probe"), std::string::npos) << outside.err;
}

// The code each frame drew at the pinned pixel, read without a screenshot: a learner's shader
// that leaves the encoding out (the encode exercise's starter) draws codes far below the
// reference's there, the panel names them as the learner's beside the reference's, and they
// are `halfway probe --fragment`'s device codes. (The floor's texture is mipmapped on the device
// and not in the reference, which alone moves that pixel by about 10 codes.)
TEST_F(PanelTest, TheProbeShowsYourShadersCodeBesideTheReferences) {
    const std::string settings = scene("gamma_correction.json") +
                                 " --width 480 --height 270 --gamma shader --transfer power "
                                 "--gamma-value 2.2 --fragment " +
                                 std::string(HALFWAY_TEST_SOURCE_DIR) +
                                 "/exercises/encode/starter.fs";
    const Outcome w = window(
        settings + " --probe 240,200 --frames 4 --no-vsync --test-panel-text " + file("panel.txt"));
    ASSERT_EQ(w.code, 0) << w.err;
    EXPECT_EQ(w.err.find("validation"), std::string::npos) << w.err;
    const nlohmann::json probe = lastJson(w.out)["probe"];
    ASSERT_TRUE(probe.contains("device")) << w.out;
    const Outcome cli = halfway("probe " + settings + " --pixel 240,200 --json");
    ASSERT_EQ(cli.code, 0) << cli.err;
    const nlohmann::json fromCli = nlohmann::json::parse(cli.out);
    int worst = 0;
    for (int c = 0; c < 3; ++c) {
        const int drawn = probe["device"]["code"][c], reference = probe["code"][c];
        EXPECT_LE(std::abs(drawn - fromCli["device"]["code"][c].get<int>()), 1) << c;
        EXPECT_EQ(probe["device"]["code_difference"][c].get<int>(), drawn - reference) << c;
        worst = std::max(worst, std::abs(drawn - reference));
    }
    EXPECT_GE(worst, 50) << probe.dump();
    const std::string text = panelText(file("panel.txt"));
    const auto code = probe["device"]["code"];
    const std::string row = "| your shader's code | " + std::to_string(code[0].get<int>()) + " " +
                            std::to_string(code[1].get<int>()) + " " +
                            std::to_string(code[2].get<int>()) + " |";
    EXPECT_NE(text.find(row), std::string::npos) << row << "\n" << text;
    EXPECT_NE(text.find("| code difference | "), std::string::npos) << text;
}

// With halfway's own shading of an untextured floor, the code drawn at the pinned pixel is the
// reference's within 1, and the panel names it as halfway's.
TEST_F(PanelTest, TheProbeShowsHalfwaysCodeWithinOneOfTheReferences) {
    const Outcome w = window(scene("hard/floor.json") +
                             " --width 480 --height 270 --probe 240,200 --frames 4 --no-vsync "
                             "--test-panel-text " +
                             file("panel.txt"));
    ASSERT_EQ(w.code, 0) << w.err;
    EXPECT_EQ(w.err.find("validation"), std::string::npos) << w.err;
    const nlohmann::json probe = lastJson(w.out)["probe"];
    ASSERT_TRUE(probe.contains("device")) << w.out;
    EXPECT_GT(probe["code"][0].get<int>(), 100) << "the pixel is lit";
    for (int c = 0; c < 3; ++c)
        EXPECT_LE(std::abs(probe["device"]["code_difference"][c].get<int>()), 1) << probe.dump();
    const std::string text = panelText(file("panel.txt"));
    EXPECT_NE(text.find("| halfway's code | "), std::string::npos) << text;
    EXPECT_EQ(text.find("your shader's code"), std::string::npos) << text;
}

namespace {

// At the window's default size the probe is seen whole without scrolling: its column ends with
// the lobe plot, whose cut at V·R = 0 is drawn in magenta (a colour the scene has nowhere at
// this view), and those lines are in the frame, in a column at the right edge.
TEST_F(PanelTest, TheProbeIsSeenWholeAtTheDefaultSize) {
    runClean(
        scene("advanced_lighting.json") +
        " --specular phong --shininess 1 --probe 640,420 --frames 3 --no-vsync --screenshot-ui " +
        file("ui.png"));
    const Image8 ui = png("ui.png");
    ASSERT_EQ(ui.width, 1280);
    ASSERT_EQ(ui.height, 720);
    long magenta = 0;
    int left = ui.width, bottom = 0;
    for (int y = 0; y < ui.height; ++y)
        for (int x = 0; x < ui.width; ++x) {
            const std::uint8_t* p = &ui.rgba[(std::size_t(y) * ui.width + x) * 4];
            if (p[0] > 200 && p[1] < 80 && p[2] > 200) {
                ++magenta;
                left = std::min(left, x);
                bottom = std::max(bottom, y);
            }
        }
    EXPECT_GE(magenta, 100) << "no lobe plot in the frame";
    EXPECT_GE(left, ui.width / 2) << "the probe is not in the right column";
    // Below the plot, its three lines of legend are in the frame too.
    EXPECT_LT(bottom, ui.height - 60);
}

} // namespace
