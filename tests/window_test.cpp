// `halfway window` under a private Xvfb: its frames equal the headless renderer's through
// either presenter (the swapchain, shared memory), B switches the specular model, resizes
// recreate the presented images cleanly and leak none, and no display means exit 3.
#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <tuple>
#include <vector>

#include <gtest/gtest.h>

#include "image/image.h"
#include "xvfb.h"

extern char** environ;

namespace {

namespace fs = std::filesystem;

using halfway::test::Xvfb;

struct Outcome {
    int code = -1;
    std::string err, out;
};

std::string scene(const std::string& name) {
    return std::string(HALFWAY_TEST_SOURCE_DIR) + "/scenes/" + name;
}

class WindowTest : public ::testing::Test {
  protected:
    static void SetUpTestSuite() { xvfb_ = new Xvfb; }
    static void TearDownTestSuite() {
        delete xvfb_;
        xvfb_ = nullptr;
    }
    void SetUp() override {
        ASSERT_FALSE(xvfb_->display().empty()) << "Xvfb did not start (Debian: xvfb)";
        const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
        std::string name = std::string(info->test_suite_name()) + "_" + info->name();
        std::replace(name.begin(), name.end(), '/', '_'); // parameterized names have slashes
        dir_ = fs::temp_directory_path() / ("halfway_window_" + name);
        fs::remove_all(dir_);
        fs::create_directories(dir_);
    }
    void TearDown() override {
        if (!HasFailure()) fs::remove_all(dir_);
    }

    // Runs `halfway ARGS` (lavapipe and validation come from the test environment).
    Outcome halfway(const std::string& args, const std::string& env = "") {
        fs::path errFile = dir_ / "stderr.txt", outFile = dir_ / "stdout.txt";
        std::string command = env + " " + HALFWAY_BINARY + " " + args + " >" + outFile.string() +
                              " 2>" + errFile.string();
        int status = std::system(command.c_str());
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
    std::string file(const std::string& name) const { return (dir_ / name).string(); }
    // Headless references of the B toggle: phong.png (Phong 8) and blinn.png (Blinn-Phong 32).
    void renderPhongAndBlinn(const std::string& sceneAndOptions) {
        ASSERT_EQ(halfway("render " + sceneAndOptions + " --specular phong --shininess 8 --png " +
                          file("phong.png"))
                      .code,
                  0);
        ASSERT_EQ(halfway("render " + sceneAndOptions +
                          " --specular blinn-phong --shininess 32 --png " + file("blinn.png"))
                      .code,
                  0);
    }

    static Xvfb* xvfb_;
    fs::path dir_;
};
Xvfb* WindowTest::xvfb_ = nullptr;

// Largest per-channel code difference, and how many pixels differ by more than `over`.
struct Difference {
    int max = 0;
    long pixelsOver = 0;
};
Difference difference(const halfway::image::Image8& a, const halfway::image::Image8& b, int over,
                      int x0 = 0, int y0 = 0, int x1 = -1, int y1 = -1) {
    Difference d;
    if (x1 < 0) x1 = a.width;
    if (y1 < 0) y1 = a.height;
    for (int y = y0; y < y1; ++y)
        for (int x = x0; x < x1; ++x) {
            int worst = 0;
            for (int c = 0; c < 3; ++c) {
                std::size_t i = (std::size_t(y) * a.width + x) * 4 + c;
                worst = std::max(worst, std::abs(int(a.rgba[i]) - int(b.rgba[i])));
            }
            d.max = std::max(d.max, worst);
            d.pixelsOver += worst > over;
        }
    return d;
}

const char* kSize = " --width 480 --height 270";

// The presenters: `--present swapchain` and `--present shm` (auto on lavapipe under Xvfb).
const char* const kPresenters[] = {"swapchain", "shm"};
std::string presentArg(const char* presenter) {
    return std::string(" --present ") + presenter;
}

class WindowModeTest : public WindowTest,
                       public ::testing::WithParamInterface<std::tuple<const char*, const char*>> {
};

// 30 frames in the window, screenshot of the last: the headless image of the same scene, mode
// and size within 1 code in every pixel (`srgb` goes through a B8G8R8A8_SRGB image, the others
// through B8G8R8A8_UNORM; `compute` copies BGRA-ordered codes into it), through each presenter.
TEST_P(WindowModeTest, ScreenshotEqualsHeadlessRender) {
    const auto [gamma, presenter] = GetParam();
    const std::string mode = std::string(" --gamma ") + gamma + kSize;
    Outcome w = window(scene("gamma_correction.json") + mode + presentArg(presenter) +
                       " --frames 30 --screenshot " + file("window.png"));
    ASSERT_EQ(w.code, 0) << w.err;
    EXPECT_EQ(w.err.find("validation"), std::string::npos) << w.err;
    Outcome r =
        halfway("render " + scene("gamma_correction.json") + mode + " --png " + file("render.png"));
    ASSERT_EQ(r.code, 0) << r.err;
    auto a = halfway::image::readPng(file("window.png"));
    auto b = halfway::image::readPng(file("render.png"));
    ASSERT_EQ(a.width, 480);
    ASSERT_EQ(a.height, 270);
    ASSERT_EQ(b.width, a.width);
    ASSERT_EQ(b.height, a.height);
    Difference d = difference(a, b, 1);
    EXPECT_LE(d.max, 1) << d.pixelsOver << " pixels differ by more than 1 code";
}
INSTANTIATE_TEST_SUITE_P(Gamma, WindowModeTest,
                         ::testing::Combine(::testing::Values("off", "srgb", "shader", "compute"),
                                            ::testing::ValuesIn(kPresenters)),
                         [](const auto& info) {
                             return std::string(std::get<0>(info.param)) + "_" +
                                    std::get<1>(info.param);
                         });

// B at frame 2: Phong 8 becomes Blinn-Phong 32 (the 4× rule), so the window's image equals the
// headless Blinn-Phong 32 image and differs measurably from Phong 8 around the highlight.
TEST_F(WindowTest, BSwitchesPhongToBlinnPhong) {
    const std::string scenePath = scene("advanced_lighting.json");
    const std::string common = std::string(kSize) + " --gamma shader";
    Outcome w = window(scenePath + common +
                       " --specular phong --shininess 8 --keys b:2 --frames 6 --screenshot " +
                       file("window.png"));
    ASSERT_EQ(w.code, 0) << w.err;
    renderPhongAndBlinn(scenePath + common);
    auto shot = halfway::image::readPng(file("window.png"));
    auto phong = halfway::image::readPng(file("phong.png"));
    auto blinn = halfway::image::readPng(file("blinn.png"));
    ASSERT_EQ(shot.width, blinn.width);
    EXPECT_LE(difference(shot, blinn, 1).max, 1);
    // The floor's lower half holds the highlight: Phong's and Blinn-Phong's differ there.
    Difference d = difference(shot, phong, 4, 0, shot.height / 2, shot.width, shot.height);
    EXPECT_GT(d.pixelsOver, 1000) << "max difference " << d.max;
}

// --orbit turns the camera every frame as per-frame data: the renderer is built once, the last
// frame is what a headless render from the turned camera shows, and --frames prints its line.
TEST_F(WindowTest, OrbitTurnsTheCameraWithoutRebuilding) {
    // 20 frames of 4.5° about +y: the camera at (0, 0, 3) ends at (3, 0, 0), looking at 0.
    Outcome w =
        window(scene("gamma_correction.json") + kSize +
               " --orbit 4.5 --frames 20 --no-vsync --verbose --screenshot " + file("orbit.png"));
    ASSERT_EQ(w.code, 0) << w.err;
    std::size_t builds = 0;
    for (std::size_t at = w.err.find("renderer built"); at != std::string::npos;
         at = w.err.find("renderer built", at + 1))
        ++builds;
    EXPECT_EQ(builds, 1u) << w.err;
    EXPECT_NE(w.out.find("{\"frames\":20,\"frame_ms\":{\"median\":"), std::string::npos) << w.out;

    std::ifstream in(scene("gamma_correction.json"));
    std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    const std::string from = "\"position\": [0, 0, 3]";
    ASSERT_NE(text.find(from), std::string::npos);
    text.replace(text.find(from), from.size(), "\"position\": [3, 0, 0]");
    std::ofstream(file("turned.json")) << text;
    ASSERT_EQ(
        halfway("render " + file("turned.json") + kSize + " --png " + file("turned.png")).code, 0);
    auto shot = halfway::image::readPng(file("orbit.png"));
    auto turned = halfway::image::readPng(file("turned.png"));
    ASSERT_EQ(shot.width, turned.width);
    EXPECT_LE(difference(shot, turned, 1).max, 1);
}

// Per settings change of a --verbose window run (keyed by its frame; 0: start-up), how many
// of its lines until the next change contain `what` (−1: lines before the first change).
std::map<int, int> countPerChange(const std::string& err, const std::string& what) {
    std::map<int, int> counts;
    int change = -1;
    std::istringstream lines(err);
    const std::string applied = "settings applied at frame ";
    for (std::string line; std::getline(lines, line);) {
        if (auto at = line.find(applied); at != std::string::npos) {
            change = std::stoi(line.substr(at + applied.size()));
            counts[change] = 0;
        } else if (line.find(what) != std::string::npos) {
            ++counts[change];
        }
    }
    return counts;
}

// Settings changes keep the scene resources: no variant is compiled twice in the run, whether
// on the render thread or by the background worker that prepares the settings one key press
// away, and the textures of T's next decode are uploaded at start-up with the first ones, so
// that no press uploads one (hardware, then shader; none shares shader's upload).
TEST_F(WindowTest, SettingsChangesReuseTexturesAndPipelines) {
    Outcome w = window(scene("advanced_lighting.json") + kSize +
                       " --gamma shader --texture-decode hardware --keys "
                       "b:2,b:4,b:6,1:8,1:10,]:12,[:14,t:16,t:18,t:20,g:22,g:24,g:26,g:28 "
                       "--frames 30 --no-vsync --verbose");
    ASSERT_EQ(w.code, 0) << w.err;
    std::map<std::string, int> compiled; // variant description → times compiled
    std::istringstream lines(w.err);
    for (std::string line; std::getline(lines, line);) {
        if (line.find("pipeline compiled") == std::string::npos) continue;
        const std::size_t colon = line.find(": ", line.find("pipeline compiled"));
        ASSERT_NE(colon, std::string::npos) << line;
        ++compiled[line.substr(colon + 2)];
    }
    // How many are compiled depends on how fast the worker is against the keys (a press may
    // come before the previous one's variant is done): only repeats are errors.
    EXPECT_FALSE(compiled.empty()) << w.err;
    for (const auto& [variant, times] : compiled)
        EXPECT_EQ(times, 1) << variant;
    const std::map<int, int> uploads = {{0, 2},  {2, 0},  {4, 0},  {6, 0},  {8, 0},
                                        {10, 0}, {12, 0}, {14, 0}, {16, 0}, {18, 0},
                                        {20, 0}, {22, 0}, {24, 0}, {26, 0}, {28, 0}};
    EXPECT_EQ(countPerChange(w.err, "texture uploaded"), uploads) << w.err;
    std::size_t builds = 0;
    for (std::size_t at = w.err.find("renderer built"); at != std::string::npos;
         at = w.err.find("renderer built", at + 1))
        ++builds;
    EXPECT_EQ(builds, 1u) << w.err;
}

// A key every frame leaves no time to compile in the background: the window keeps drawing
// what is ready, and its last frame still waits for the settings the script asked for, so the
// screenshot is the headless image of those settings (A: inverse-square to none, ]: 64 to 128,
// T: hardware to shader decode, B: Blinn-Phong 128 to Phong 32).
TEST_F(WindowTest, ScreenshotAfterKeysEqualsTheirHeadlessRender) {
    Outcome w =
        window(scene("gamma_correction.json") + kSize +
               " --keys a:2,]:3,t:4,b:5 --frames 7 --no-vsync --screenshot " + file("window.png"));
    ASSERT_EQ(w.code, 0) << w.err;
    Outcome r = halfway("render " + scene("gamma_correction.json") + kSize +
                        " --attenuation none --specular phong --shininess 32 --texture-decode "
                        "shader --png " +
                        file("render.png"));
    ASSERT_EQ(r.code, 0) << r.err;
    auto shot = halfway::image::readPng(file("window.png"));
    auto render = halfway::image::readPng(file("render.png"));
    ASSERT_EQ(shot.width, render.width);
    ASSERT_EQ(shot.height, render.height);
    EXPECT_LE(difference(shot, render, 1).max, 1);
}

// M steps the map decode. In a scene whose maps are read as stored (their own encoding), one
// press decodes both as sRGB: the image `render --map-decode srgb` draws, measurably another
// than the maps' own. The maps M reaches were uploaded at start-up with the first ones, so the
// press uploads none (and M back to linear finds the start's). In a scene without maps M
// changes nothing: no settings are applied at its frame.
TEST_F(WindowTest, MDecodesTheMapsAsSrgb) {
    const std::string maps =
        std::string(HALFWAY_TEST_SOURCE_DIR) + "/tests/data/wood_maps.json" + kSize;
    Outcome w = window(maps + " --keys m:5 --frames 10 --no-vsync --verbose --screenshot " +
                       file("window.png"));
    ASSERT_EQ(w.code, 0) << w.err;
    EXPECT_EQ(w.err.find("validation"), std::string::npos) << w.err;
    ASSERT_EQ(halfway("render " + maps + " --map-decode srgb --png " + file("srgb.png")).code, 0);
    ASSERT_EQ(halfway("render " + maps + " --png " + file("own.png")).code, 0);
    const auto shot = halfway::image::readPng(file("window.png"));
    const auto srgb = halfway::image::readPng(file("srgb.png"));
    const auto own = halfway::image::readPng(file("own.png"));
    ASSERT_EQ(shot.width, srgb.width);
    EXPECT_LE(difference(shot, srgb, 1).max, 1);
    EXPECT_GT(difference(own, srgb, 4).pixelsOver, 1000) << "the maps' decode changes nothing";
    const std::map<int, int> uploads = {{0, 4}, {5, 0}}; // a normal and a specular map each
    EXPECT_EQ(countPerChange(w.err, "map uploaded"), uploads) << w.err;

    Outcome none = window(scene("gamma_correction.json") + kSize +
                          " --keys m:5 --frames 8 --no-vsync --verbose");
    ASSERT_EQ(none.code, 0) << none.err;
    EXPECT_EQ(none.err.find("settings applied at frame 5"), std::string::npos) << none.err;
    EXPECT_EQ(none.err.find("map uploaded"), std::string::npos) << none.err;
}

class WindowPresenterTest : public WindowTest, public ::testing::WithParamInterface<const char*> {};
INSTANTIATE_TEST_SUITE_P(Presenters, WindowPresenterTest, ::testing::ValuesIn(kPresenters));

// A resize through GLFW at frame 5: the presented images are recreated (the screenshot has the
// new size) and the validation layer stays silent (exit 0 with it on).
TEST_P(WindowPresenterTest, ResizeRecreatesThePresentedImages) {
    Outcome w = window(scene("gamma_correction.json") + kSize + presentArg(GetParam()) +
                       " --gamma compute --resize-at 5:320x200 --frames 15 --screenshot " +
                       file("resized.png"));
    ASSERT_EQ(w.code, 0) << w.err;
    EXPECT_EQ(w.err.find("validation"), std::string::npos) << w.err;
    auto shot = halfway::image::readPng(file("resized.png"));
    EXPECT_EQ(shot.width, 320);
    EXPECT_EQ(shot.height, 200);
}

// The numbers in the --verbose lines that contain `what`, each read just before `before` (e.g.
// "segments held" in "..., 2 segments held").
std::vector<int> numbersBefore(const std::string& err, const std::string& what,
                               const std::string& before) {
    std::vector<int> numbers;
    std::istringstream lines(err);
    for (std::string line; std::getline(lines, line);) {
        const std::size_t at = line.find(before);
        if (line.find(what) == std::string::npos || at == std::string::npos || at == 0) continue;
        std::size_t start = line.find_last_not_of("0123456789", at - 2);
        start = start == std::string::npos ? 0 : start + 1;
        if (start + 1 >= at) continue; // no number there
        numbers.push_back(std::stoi(line.substr(start, at - 1 - start)));
    }
    return numbers;
}

// 50 resizes, two frames apart, between two sizes: each recreation leaves the shared-memory
// presenter's process holding its two segments, as the system counts them (a segment not
// detached by either side would add one), the validation layer (which reports images,
// buffers and memory not freed at device destruction) stays silent, and the last frame still
// equals the headless render at its size.
TEST_F(WindowTest, FiftyResizesLeakNoSegments) {
    std::string resizes;
    for (int i = 0; i < 50; ++i)
        resizes += (i ? "," : "") + std::to_string(2 + 2 * i) + (i % 2 ? ":480x270" : ":320x200");
    Outcome w = window(scene("gamma_correction.json") + kSize +
                       " --present shm --no-vsync --verbose --gamma srgb --resize-at " + resizes +
                       " --frames 106 --screenshot " + file("window.png"));
    ASSERT_EQ(w.code, 0) << w.err;
    EXPECT_EQ(w.err.find("validation"), std::string::npos) << w.err;
    const std::vector<int> held = numbersBefore(w.err, "shm presenter: ", "segments held");
    EXPECT_GE(held.size(), 51u) << w.err; // the first size and one per resize
    for (int n : held)
        EXPECT_EQ(n, 2) << w.err;
    Outcome r = halfway("render " + scene("gamma_correction.json") + kSize +
                        " --gamma srgb --png " + file("render.png"));
    ASSERT_EQ(r.code, 0) << r.err;
    auto a = halfway::image::readPng(file("window.png"));
    auto b = halfway::image::readPng(file("render.png"));
    ASSERT_EQ(a.width, b.width);
    ASSERT_EQ(a.height, b.height);
    EXPECT_LE(difference(a, b, 1).max, 1);
}

// The same 50 resizes through the swapchain: every recreated swapchain has as many images as
// the first, and the validation layer stays silent.
TEST_F(WindowTest, FiftyResizesKeepTheSwapchainsImageCount) {
    std::string resizes;
    for (int i = 0; i < 50; ++i)
        resizes += (i ? "," : "") + std::to_string(2 + 2 * i) + (i % 2 ? ":480x270" : ":320x200");
    Outcome w = window(scene("gamma_correction.json") + kSize +
                       " --present swapchain --no-vsync --verbose --resize-at " + resizes +
                       " --frames 106");
    ASSERT_EQ(w.code, 0) << w.err;
    EXPECT_EQ(w.err.find("validation"), std::string::npos) << w.err;
    const std::vector<int> images = numbersBefore(w.err, "swapchain presenter: ", "images");
    ASSERT_GE(images.size(), 51u) << w.err;
    for (int n : images)
        EXPECT_EQ(n, images.front()) << w.err;
}

// On a CPU device under X11, auto takes the shared-memory presenter, and Xvfb shares memory.
TEST_F(WindowTest, AutoPresentsThroughSharedMemoryOnLavapipe) {
    Outcome w = window(scene("gamma_correction.json") + kSize + " --frames 3 --verbose");
    ASSERT_EQ(w.code, 0) << w.err;
    EXPECT_NE(w.err.find("present: auto takes shm (a CPU device, an X11 display)"),
              std::string::npos)
        << w.err;
    EXPECT_NE(w.err.find("XShmPutImage (the server maps the images)"), std::string::npos) << w.err;
}

// A server without MIT-SHM: the shared-memory presenter falls back to XPutImage by itself,
// and the window's frame is still the headless render's.
TEST_F(WindowTest, NoSharedMemoryFallsBackToPutImage) {
    Xvfb plain({"-extension", "MIT-SHM"});
    ASSERT_FALSE(plain.display().empty()) << "Xvfb -extension MIT-SHM did not start";
    const std::string common = scene("gamma_correction.json") + kSize + " --gamma shader";
    Outcome w =
        halfway("window " + common + " --frames 5 --verbose --screenshot " + file("window.png"),
                "DISPLAY=" + plain.display());
    ASSERT_EQ(w.code, 0) << w.err;
    EXPECT_EQ(w.err.find("validation"), std::string::npos) << w.err;
    EXPECT_NE(w.err.find("XPutImage (the server has no MIT-SHM extension)"), std::string::npos)
        << w.err;
    EXPECT_NE(w.err.find("images for XPutImage, 0 segments held"), std::string::npos) << w.err;
    Outcome r = halfway("render " + common + " --png " + file("render.png"));
    ASSERT_EQ(r.code, 0) << r.err;
    auto a = halfway::image::readPng(file("window.png"));
    auto b = halfway::image::readPng(file("render.png"));
    ASSERT_EQ(a.width, b.width);
    EXPECT_LE(difference(a, b, 1).max, 1);
}

TEST_F(WindowTest, BadPresentIsUsageError) {
    Outcome w = window("--present gl --frames 1");
    EXPECT_EQ(w.code, 2) << w.err;
    EXPECT_NE(w.err.find("--present"), std::string::npos) << w.err;
}

// On lavapipe the window opens the cache warmer's device beside its own (validation on for
// both: a message on either exits 1); --cache-warmer off opens none; another value is refused.
// What the warmer leaves in Mesa's cache is cache_warmer_test's.
TEST_F(WindowTest, TheCacheWarmerRunsBesideTheWindowAndOffOpensNone) {
    const std::string env =
        "DISPLAY=" + xvfb_->display() + " MESA_SHADER_CACHE_DIR=" + file("mesa-cache");
    const std::string run =
        "window " + scene("gamma_correction.json") + kSize + " --frames 40 --ui off --verbose";
    Outcome on = halfway(run, env);
    ASSERT_EQ(on.code, 0) << on.err;
    EXPECT_NE(on.err.find("the cache warmer drew "), std::string::npos) << on.err;
    EXPECT_EQ(on.err.find("the cache warmer: "), std::string::npos) << on.err;
    Outcome off = halfway(run + " --cache-warmer off", env);
    ASSERT_EQ(off.code, 0) << off.err;
    EXPECT_EQ(off.err.find("cache warmer"), std::string::npos) << off.err;
    Outcome bad = window("--cache-warmer maybe --frames 1");
    EXPECT_EQ(bad.code, 2) << bad.err;
    EXPECT_NE(bad.err.find("--cache-warmer"), std::string::npos) << bad.err;
}

// The screenshot's EXR is the linear radiance of the same frame: the headless EXR. So is P's, at
// a frame after the screenshot's targets were built ahead (read on the files' thread), and its
// PNG is the headless image.
TEST_F(WindowTest, ScreenshotExrIsTheLinearRadiance) {
    Outcome w = window(scene("gamma_correction.json") + kSize + " --frames 3 --screenshot " +
                       file("shot.exr"));
    ASSERT_EQ(w.code, 0) << w.err;
    ASSERT_TRUE(fs::exists(file("shot.png")));
    Outcome p = halfway("window " + scene("gamma_correction.json") + kSize +
                            " --keys p:40 --frames 45 --no-vsync",
                        "cd " + dir_.string() + " && DISPLAY=" + xvfb_->display());
    ASSERT_EQ(p.code, 0) << p.err;
    EXPECT_EQ(p.err.find("validation"), std::string::npos) << p.err;
    ASSERT_EQ(halfway("render " + scene("gamma_correction.json") + kSize + " --exr " +
                      file("render.exr") + " --png " + file("render.png"))
                  .code,
              0);
    const auto b = halfway::image::readExr(file("render.exr"));
    for (const char* shot : {"shot.exr", "halfway-window-0.exr"}) {
        SCOPED_TRACE(shot);
        const auto a = halfway::image::readExr(file(shot));
        ASSERT_EQ(a.rgba.size(), b.rgba.size());
        double worst = 0;
        for (std::size_t i = 0; i < a.rgba.size(); ++i)
            worst = std::max(worst, double(std::abs(a.rgba[i] - b.rgba[i])));
        EXPECT_LE(worst, 1e-6);
    }
    EXPECT_LE(difference(halfway::image::readPng(file("halfway-window-0.png")),
                         halfway::image::readPng(file("render.png")), 1)
                  .max,
              1);
}

// --split: each half of the split window's screenshot is, code for code, the same columns of a
// full-window screenshot of that side's settings; only the columns within 4 of the middle (the
// divider's, at most 8 wide) may differ from both.
struct SplitPair {
    const char* name;
    const char* scene;
    const char* left; // --split's side
    const char* right;
    const char* leftOptions; // the same settings as window options
    const char* rightOptions;
};

// Test names and failure messages show the pair by name, not as bytes.
void PrintTo(const SplitPair& pair, std::ostream* out) {
    *out << pair.name;
}

class WindowSplitTest : public WindowTest,
                        public ::testing::WithParamInterface<std::tuple<SplitPair, const char*>> {
  protected:
    // Columns [x0, x1) of a and b: the pixels that differ in any code.
    static long differing(const halfway::image::Image8& a, const halfway::image::Image8& b, int x0,
                          int x1) {
        return difference(a, b, 0, x0, 0, x1, a.height).pixelsOver;
    }
};

TEST_P(WindowSplitTest, EachHalfEqualsAFullWindowOfItsSide) {
    const SplitPair& p = std::get<0>(GetParam());
    const std::string common =
        scene(p.scene) + kSize + presentArg(std::get<1>(GetParam())) + " --frames 3 --screenshot ";
    Outcome split = window(common + file("split.png") + " --split " + p.left + " " + p.right);
    ASSERT_EQ(split.code, 0) << split.err;
    Outcome left = window(common + file("left.png") + " " + p.leftOptions);
    ASSERT_EQ(left.code, 0) << left.err;
    Outcome right = window(common + file("right.png") + " " + p.rightOptions);
    ASSERT_EQ(right.code, 0) << right.err;
    auto s = halfway::image::readPng(file("split.png"));
    auto l = halfway::image::readPng(file("left.png"));
    auto r = halfway::image::readPng(file("right.png"));
    ASSERT_EQ(s.width, 480);
    ASSERT_EQ(l.width, s.width);
    ASSERT_EQ(r.width, s.width);
    const int middle = s.width / 2;
    EXPECT_GT(differing(l, r, 0, s.width), 0) << "the two sides show the same image";
    EXPECT_EQ(differing(s, l, 0, middle - 4), 0) << "left half is not " << p.left << "'s";
    EXPECT_EQ(differing(s, r, middle + 4, s.width), 0) << "right half is not " << p.right << "'s";
}

INSTANTIATE_TEST_SUITE_P(
    Pairs, WindowSplitTest,
    ::testing::Combine(
        ::testing::Values(
            SplitPair{"PhongBlinnExponent1", "advanced_lighting.json", "specular=phong,shininess=1",
                      "specular=blinn-phong,shininess=1", "--specular phong --shininess 1",
                      "--specular blinn-phong --shininess 1"},
            SplitPair{"GammaOffSrgb", "advanced_lighting.json", "gamma=off", "gamma=srgb",
                      "--gamma off", "--gamma srgb"},
            SplitPair{"SrgbCompute", "gamma_correction.json", "gamma=srgb", "gamma=compute",
                      "--gamma srgb", "--gamma compute"}),
        ::testing::ValuesIn(kPresenters)),
    [](const auto& info) {
        return std::string(std::get<0>(info.param).name) + "_" + std::get<1>(info.param);
    });

// V splits the window with both halves as they were, Tab hands the keys to the right half, and
// G there changes only its gamma (not its texture decode, as a G press never does).
TEST_F(WindowTest, VSplitsAndTabChoosesTheRightHalf) {
    const std::string common = scene("advanced_lighting.json") + kSize + " --frames 5";
    Outcome keyed =
        window(common + " --gamma off --keys v:1,tab:2,g:3 --screenshot " + file("keyed.png"));
    ASSERT_EQ(keyed.code, 0) << keyed.err;
    Outcome split =
        window(common + " --split gamma=off gamma=srgb,texture-decode=none --screenshot " +
               file("split.png"));
    ASSERT_EQ(split.code, 0) << split.err;
    auto a = halfway::image::readPng(file("keyed.png"));
    auto b = halfway::image::readPng(file("split.png"));
    ASSERT_EQ(a.width, b.width);
    EXPECT_EQ(difference(a, b, 0).pixelsOver, 0);
}

// The split view is built ahead once the settings have stayed the same for 30 frames: V then
// shows the same halves as V at once, a key between the build and V is in both halves, and V
// again shows the single view as it was.
TEST_F(WindowTest, VAfterTheSplitIsBuiltAheadShowsTheSameFrames) {
    const std::string common = scene("advanced_lighting.json") + kSize;
    auto shot = [&](const std::string& args, const std::string& name) {
        const Outcome w = window(common + args + " --screenshot " + file(name));
        EXPECT_EQ(w.code, 0) << w.err;
        EXPECT_EQ(w.err.find("validation"), std::string::npos) << w.err;
        return halfway::image::readPng(file(name));
    };
    const auto split =
        shot(" --frames 5 --split gamma=off gamma=srgb,texture-decode=none", "a.png");
    const auto ahead = shot(" --gamma off --keys v:40,tab:41,g:42 --frames 44", "b.png");
    EXPECT_EQ(difference(split, ahead, 0).pixelsOver, 0);
    const auto keyedSplit = shot(" --frames 5 --split gamma=off,specular=phong,shininess=8 "
                                 "gamma=srgb,texture-decode=none,specular=phong,shininess=8",
                                 "c.png");
    const auto keyedAhead = shot(" --gamma off --keys b:38,v:40,tab:41,g:42 --frames 44", "d.png");
    EXPECT_EQ(difference(keyedSplit, keyedAhead, 0).pixelsOver, 0);
    const auto single = shot(" --gamma off --frames 5", "e.png");
    const auto back = shot(" --gamma off --keys v:40,v:45 --frames 48", "f.png");
    EXPECT_EQ(difference(single, back, 0).pixelsOver, 0);
}

// D: the right half shows `render --split ... --diff`'s heat map, its scale bar over the half's
// bottom rows (28, as under the headless map).
TEST_F(WindowTest, DShowsTheDifferenceMapInTheRightHalf) {
    const std::string sides =
        " --split specular=phong,shininess=1 specular=blinn-phong,shininess=1";
    const std::string common = scene("advanced_lighting.json") + kSize + sides;
    Outcome w = window(common + " --keys d:1 --frames 4 --screenshot " + file("window.png"));
    ASSERT_EQ(w.code, 0) << w.err;
    Outcome r = halfway("render " + common + " --diff " + file("diff.png"));
    ASSERT_EQ(r.code, 0) << r.err;
    auto shot = halfway::image::readPng(file("window.png"));
    auto map = halfway::image::readPng(file("diff.png"));
    ASSERT_EQ(map.width, shot.width);
    const int rows = shot.height - 28;
    map.height = shot.height; // rows of the map itself only, below
    map.rgba.resize(std::size_t(shot.width) * shot.height * 4);
    Difference d = difference(shot, map, 0, shot.width / 2 + 4, 0, shot.width, rows);
    EXPECT_EQ(d.pixelsOver, 0) << "max difference " << d.max;
    // And the map is not all black: Phong and Blinn-Phong differ at exponent 1.
    halfway::image::Image8 black{shot.width, shot.height,
                                 std::vector<std::uint8_t>(shot.rgba.size(), 0)};
    EXPECT_GT(difference(shot, black, 0, shot.width / 2 + 4, 0, shot.width, rows).pixelsOver, 1000);
}

// An error inside the frame loop (the screenshot's folder does not exist, which shows only when
// the last frame is saved): exit 1 with one line naming the file, and the validation layer (on
// in these tests) silent while the renderer, the swapchain and their semaphores go. The write
// comes after the wait for its own frame, so no frame is in flight here: the idle wait itself
// is FailedAcquireWaitsForTheFrameInFlight's.
TEST_F(WindowTest, ErrorInTheFrameLoopExitsWithOneLine) {
    Outcome w = window(scene("gamma_correction.json") + kSize +
                       " --no-vsync --frames 4 --screenshot " + file("missing/shot.png"));
    EXPECT_EQ(w.code, 1) << w.err;
    EXPECT_EQ(w.err.find("validation"), std::string::npos) << w.err;
    EXPECT_EQ(w.err.rfind("halfway: ", 0), 0u) << w.err;
    EXPECT_NE(w.err.find(file("missing/shot.png")), std::string::npos) << w.err;
    EXPECT_EQ(std::count(w.err.begin(), w.err.end(), '\n'), 1) << w.err;
    EXPECT_FALSE(fs::exists(file("missing")));
}

// A throw while the previous frame may still execute: the acquire of frame 4 fails (injected by
// --test-faults acquire-error; lavapipe under Xvfb never fails one) right after frame 3 was
// submitted, which nothing has waited for. The validation layer counts a submission in flight
// until the application has seen it finish, so without the idle wait it reports the renderer's
// descriptor sets and pipelines destroyed in use, however fast the device was; 64 lights at
// 1280x720 also keep frame 3 busy on lavapipe's queue thread for tens of milliseconds.
// The shared-memory presenter fails its frame 4 at the same point (its begin()), where it has
// already waited for frame 3; the same exit and silence hold.
TEST_P(WindowPresenterTest, FailedAcquireWaitsForTheFrameInFlight) {
    Outcome w = halfway("window " + scene("hard/many_lights.json") + presentArg(GetParam()) +
                            " --width 1280 --height 720 --no-vsync --frames 8"
                            " --test-faults acquire-error=4",
                        "DISPLAY=" + xvfb_->display());
    EXPECT_EQ(w.code, 1) << w.err;
    EXPECT_EQ(w.err.find("validation"), std::string::npos) << w.err;
    EXPECT_EQ(w.err.rfind("halfway: ", 0), 0u) << w.err;
    EXPECT_NE(w.err.find("--test-faults acquire-error"), std::string::npos) << w.err;
    EXPECT_EQ(std::count(w.err.begin(), w.err.end(), '\n'), 1) << w.err;
}

// Iterations that present nothing (an out-of-date acquire, injected at frames 2, 4 and 5 by
// --test-faults out-of-date) come back to the same frame: its scripted keys are pressed
// once, not again. B at frame 2 toggles once (Phong 8 -> Blinn-Phong 32; twice would be Phong
// 8 again), the P screenshot asked for at frame 4 and --screenshot's at the last frame, 5,
// are both written, each once. Out of date, the shared-memory presenter recreates its images.
TEST_P(WindowPresenterTest, SkippedFramesPressTheirKeysOnce) {
    const std::string scenePath = scene("advanced_lighting.json");
    const std::string common = std::string(kSize) + " --gamma shader";
    // P saves halfway-window-N.png and .exr in the working folder.
    Outcome w = halfway("window " + scenePath + common +
                            " --specular phong --shininess 8 --keys b:2,p:4 --frames 6 "
                            "--no-vsync --test-faults out-of-date=2,4,5" +
                            presentArg(GetParam()) + " --screenshot " + file("window.png"),
                        "cd " + dir_.string() + " && DISPLAY=" + xvfb_->display());
    ASSERT_EQ(w.code, 0) << w.err;
    EXPECT_EQ(w.err.find("validation"), std::string::npos) << w.err;
    renderPhongAndBlinn(scenePath + common);
    ASSERT_TRUE(fs::exists(file("window.png"))) << w.err;
    ASSERT_TRUE(fs::exists(file("halfway-window-0.png"))) << w.err;
    EXPECT_FALSE(fs::exists(file("halfway-window-1.png"))) << w.err;
    auto phong = halfway::image::readPng(file("phong.png"));
    auto blinn = halfway::image::readPng(file("blinn.png"));
    for (const char* shot : {"window.png", "halfway-window-0.png"}) {
        SCOPED_TRACE(shot);
        auto image = halfway::image::readPng(file(shot));
        ASSERT_EQ(image.width, blinn.width);
        EXPECT_LE(difference(image, blinn, 1).max, 1);
        Difference d = difference(image, phong, 4, 0, image.height / 2, image.width, image.height);
        EXPECT_GT(d.pixelsOver, 1000) << "max difference " << d.max;
    }
}

TEST_F(WindowTest, BadTestFaultIsUsageError) {
    for (const char* faults : {"out-of-date=2,x", "acquire-error=3,4", "lost-device=2"}) {
        SCOPED_TRACE(faults);
        Outcome w = halfway(std::string("window --frames 1 --test-faults ") + faults,
                            "DISPLAY=" + xvfb_->display());
        EXPECT_EQ(w.code, 2) << w.err;
        EXPECT_NE(w.err.find("--test-faults"), std::string::npos) << w.err;
    }
}

// The faults are for the tests: --help does not offer them.
TEST_F(WindowTest, TestFaultsAreHiddenFromHelp) {
    Outcome w = halfway("window --help", "DISPLAY=" + xvfb_->display());
    EXPECT_EQ(w.code, 0) << w.err;
    EXPECT_NE(w.out.find("--no-vsync"), std::string::npos) << w.out;
    EXPECT_EQ(w.out.find("test-faults"), std::string::npos) << w.out;
}

TEST_F(WindowTest, NoDisplayExitsThree) {
    Outcome w = halfway("window --frames 1", "env -u DISPLAY -u WAYLAND_DISPLAY");
    EXPECT_EQ(w.code, 3) << w.err;
    EXPECT_NE(w.err.find("no display"), std::string::npos) << w.err;
}

TEST_F(WindowTest, BadKeyScriptIsUsageError) {
    Outcome w = window("--keys q:x --frames 1");
    EXPECT_EQ(w.code, 2) << w.err;
    EXPECT_NE(w.err.find("--keys"), std::string::npos) << w.err;
}

} // namespace

namespace {

std::string source(const std::string& path) {
    return std::string(HALFWAY_TEST_SOURCE_DIR) + "/" + path;
}
std::string slurp(const fs::path& file) {
    std::ifstream in(file, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}
// As an editor saves: a new file renamed over the old one.
void save(const fs::path& file, const std::string& text) {
    const fs::path temporary = file.string() + ".swp";
    std::ofstream(temporary, std::ios::binary) << text;
    fs::rename(temporary, file);
}

// With a shader of one's own, V splits it against halfway's built-in shading of the same
// settings: the left half is the learner's render, the right one the built-in.
TEST_F(WindowTest, VSplitsYourShaderAgainstTheBuiltIn) {
    const std::string settings = scene("gamma_correction.json") + kSize +
                                 " --gamma shader --transfer power --gamma-value 2.2";
    const std::string mine = " --fragment " + source("exercises/encode/starter.fs");
    ASSERT_EQ(halfway("render " + settings + mine + " --png " + file("mine.png")).code, 0);
    ASSERT_EQ(halfway("render " + settings + " --png " + file("builtin.png")).code, 0);
    const Outcome w =
        window(settings + mine + " --frames 5 --keys v:1 --screenshot " + file("split.png"));
    ASSERT_EQ(w.code, 0) << w.err;
    const auto split = halfway::image::readPng(file("split.png"));
    const auto a = halfway::image::readPng(file("mine.png"));
    const auto b = halfway::image::readPng(file("builtin.png"));
    const int w2 = split.width / 2, margin = 4; // the divider's columns left out
    EXPECT_EQ(difference(split, a, 1, 0, 0, w2 - margin).pixelsOver, 0);
    EXPECT_EQ(difference(split, b, 1, w2 + margin, 0).pixelsOver, 0);
    EXPECT_GT(difference(a, b, 1).pixelsOver, 1000) << "the starter must differ from the built-in";
}

// A frame of the learner's shader past --timeout (every pixel loops as long as lavapipe lets
// it, about a second a frame at 160×90) is waited for, not the end of the window: the window
// goes back to halfway's own shader, says so, and its last frame is the built-in render.
TEST_F(WindowTest, AShaderPastTheTimeoutIsLeftForHalfwaysOwn) {
    const fs::path loop = dir_ / "loop.frag";
    std::ofstream(loop) << "#version 330 core\nout vec4 FragColor;\nin vec2 TexCoords;\n"
                           "uniform float shininess;\nvoid main() {\n    float x = TexCoords.x;\n"
                           "    while (x > -1.0) x = sin(x * shininess + 0.5);\n"
                           "    FragColor = vec4(x);\n}\n";
    const std::string settings = scene("advanced_lighting.json") + " --width 160 --height 90";
    ASSERT_EQ(halfway("render " + settings + " --png " + file("builtin.png")).code, 0);
    const Outcome w = window(settings + " --fragment " + loop.string() +
                             " --timeout 0.3 --ui off --frames 12 --screenshot " + file("w.png"));
    ASSERT_EQ(w.code, 0) << w.err;
    EXPECT_NE(w.err.find(loop.string() + " did not finish a frame within 0.3 s"), std::string::npos)
        << w.err;
    EXPECT_NE(w.err.find("halfway's own shader draws"), std::string::npos) << w.err;
    EXPECT_EQ(difference(halfway::image::readPng(file("w.png")),
                         halfway::image::readPng(file("builtin.png")), 0)
                  .pixelsOver,
              0);
}

// Beside a learner's shader, the split view's built-in side needs pipelines of its own: the
// split view built ahead has them compiled by the worker, not in a frame on the render thread.
TEST_F(WindowTest, TheSplitViewBuiltAheadBesideALearnersShaderCompilesInTheBackground) {
    const Outcome w = window(scene("advanced_lighting.json") + kSize + " --fragment " +
                             source("tests/data/exercises/blinn-phong.fs") +
                             " --frames 400 --no-vsync --ui off --verbose");
    ASSERT_EQ(w.code, 0) << w.err;
    const std::size_t background = w.err.find("(background): specularModel=");
    EXPECT_NE(background, std::string::npos) << "the split view's side was not built ahead\n"
                                             << w.err;
    EXPECT_EQ(w.err.find("pipeline compiled: specularModel="), std::string::npos)
        << "a built-in pipeline compiled on the render thread\n"
        << w.err;
}

// `window --exercise`: the starter is checked and its mistake named; a save that does not
// compile leaves the last good shader drawing and says why with the line; the next save is
// drawn (--verbose's reload line, its frames paced while it is built) and passes, and the last
// frame is its render.
TEST_F(WindowTest, ASaveIsDrawnAndCheckedLive) {
    const fs::path shader = dir_ / "encode.fs";
    fs::copy_file(source("exercises/encode/starter.fs"), shader);
    const fs::path err = dir_ / "live_stderr.txt";
    const std::string command = "cd " + dir_.string() + " && DISPLAY=" + xvfb_->display() +
                                " HALFWAY_CACHE_DIR=" + (dir_ / "cache").string() + " " +
                                HALFWAY_BINARY + " window --exercise encode" + kSize +
                                " --frames 1200 --no-vsync --verbose --screenshot " +
                                file("live.png") + " >/dev/null 2>" + err.string();
    pid_t pid = 0;
    const char* argv[] = {"sh", "-c", command.c_str(), nullptr};
    ASSERT_EQ(posix_spawn(&pid, "/bin/sh", nullptr, nullptr, const_cast<char**>(argv), environ), 0);
    // Each step waits for the window to say it took the one before (30 s at most).
    int status = 0;
    bool exited = false;
    auto await = [&](const std::string& text) {
        for (int i = 0; i < 3000 && !exited; ++i) {
            if (slurp(err).find(text) != std::string::npos) return true;
            exited = waitpid(pid, &status, WNOHANG) == pid;
            usleep(10000);
        }
        return slurp(err).find(text) != std::string::npos;
    };
    EXPECT_TRUE(await("window: watching ")) << slurp(err);
    EXPECT_TRUE(await("exercise encode (save 0, ")) << slurp(err);
    save(shader, slurp(shader) + "\nthis does not compile\n");
    EXPECT_TRUE(await("does not compile (save 1)")) << slurp(err);
    save(shader, slurp(source("tests/data/exercises/encode.fs")));
    EXPECT_TRUE(await("reloaded (save 2)")) << slurp(err);
    if (!exited) {
        ASSERT_EQ(waitpid(pid, &status, 0), pid);
    }
    EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << slurp(err);
    const std::string log = slurp(err);
    EXPECT_NE(log.find("FAIL: your image matches \"not encoded\""), std::string::npos) << log;
    EXPECT_NE(log.find("encode.fs:42: "), std::string::npos) << log; // the appended line
    EXPECT_NE(log.find("ms from the save seen to the first frame drawn with it"), std::string::npos)
        << log;
    // The frames waiting for a save's pipeline, code and check leave the cores to them (a CPU
    // device).
    EXPECT_NE(log.find(" times the median, while the new shading was built or checked"), std::string::npos)
        << log;
    EXPECT_NE(log.find("exercise encode (save 2, "), std::string::npos) << log;
    EXPECT_NE(log.find("PASS: every case within 1 code"), std::string::npos) << log;
    EXPECT_EQ(log.find("validation"), std::string::npos) << log;

    ASSERT_EQ(halfway("render " + scene("gamma_correction.json") + kSize +
                      " --gamma shader --transfer power --gamma-value 2.2 --fragment " +
                      source("tests/data/exercises/encode.fs") + " --png " + file("solution.png"))
                  .code,
              0);
    // Within a code, as the window's frames of these settings are of the headless ones.
    EXPECT_EQ(difference(halfway::image::readPng(file("live.png")),
                         halfway::image::readPng(file("solution.png")), 1)
                  .pixelsOver,
              0);
}

} // namespace
