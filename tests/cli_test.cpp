// The command line as a user meets it: exit codes, one-line messages that name the problem,
// and no output file left behind on failure (docs/cli.md's exit codes).
#include <array>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <regex>
#include <string>
#include <sys/stat.h>

#include <vulkan/vulkan_core.h>

#include <gtest/gtest.h>

#include "run_halfway.h"

namespace {

namespace fs = std::filesystem;

using halfway::test::Outcome;

Outcome halfway(const std::string& args) {
    return halfway::test::runHalfway(args);
}

class CliTest : public halfway::test::ScratchTest {
  protected:
    std::string png() const { return (dir_ / "out.png").string(); }
    // Neither the output nor a temporary file of it may be left in the folder.
    void expectNoOutput() const {
        EXPECT_FALSE(fs::exists(dir_ / "out.png")) << "an output file was left behind";
        for (const auto& entry : fs::directory_iterator(dir_))
            EXPECT_NE(entry.path().filename().string()[0], '.')
                << "temporary file left: " << entry.path();
    }
    std::string read(const fs::path& file) const {
        std::ifstream in(file, std::ios::binary);
        return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
    }
    // A scene whose one quad is textured with `texture` (a file in the scratch folder).
    fs::path texturedScene(const std::string& name, const std::string& texture) {
        std::string text = kValidScene;
        text.replace(text.find("\"size\": [4, 4]"), 14,
                     R"("size": [4, 4], "material": {"texture": {"file": ")" + texture + R"("}})");
        return write(name, text);
    }
    // A usage error (exit 2) that names every word given, with every file in `kept` unchanged.
    void expectRefused(const Outcome& run, std::initializer_list<std::string> words,
                       std::initializer_list<std::pair<fs::path, std::string>> kept = {}) const {
        EXPECT_EQ(run.code, 2) << run.err;
        expectMessage(run, words);
        for (const auto& [file, bytes] : kept)
            EXPECT_EQ(read(file), bytes) << file << " was written over";
    }
    static const char* kValidScene;
    // A failure's message: one line, prefixed "halfway: ", containing every word given.
    static void expectMessage(const Outcome& run, std::initializer_list<std::string> words) {
        EXPECT_EQ(run.err.rfind("halfway: ", 0), 0u) << run.err;
        EXPECT_EQ(std::count(run.err.begin(), run.err.end(), '\n'), 1)
            << "not one line: " << run.err;
        for (const auto& word : words)
            EXPECT_NE(run.err.find(word), std::string::npos)
                << "message lacks \"" << word << "\": " << run.err;
    }
};

const char* CliTest::kValidScene = R"({
  "camera": {"position": [0, 1, 3], "target": [0, -0.5, 0]},
  "lights": [{"position": [0, 1, 0], "color": [1, 1, 1]}],
  "objects": [{"type": "quad", "center": [0, -0.5, 0], "normal": [0, 1, 0], "tangent": [1, 0, 0], "size": [4, 4]}]
})";

TEST_F(CliTest, RendersAValidSceneAndPrintsTiming) {
    auto scene = write("ok.json", kValidScene);
    Outcome run = halfway("render " + scene.string() + " --width 64 --height 36 --png " + png() +
                          " --timing --frames 3");
    ASSERT_EQ(run.code, 0) << run.err;
    EXPECT_TRUE(fs::exists(png()));
    EXPECT_NE(run.out.find("\"frames\":3"), std::string::npos) << run.out;
    EXPECT_NE(run.out.find("\"gpu_ms\""), std::string::npos);
    EXPECT_NE(run.out.find("\"readback\""), std::string::npos);
    EXPECT_EQ(std::count(run.out.begin(), run.out.end(), '\n'), 1)
        << "stdout must be one JSON line";
    EXPECT_EQ(run.err, "");
}

// Outputs are renamed into place, so an output that is no regular file (here a pipe) is refused
// before anything is written rather than replaced by a plain file.
TEST_F(CliTest, AnOutputThatIsNoRegularFileIsRefused) {
    auto scene = write("ok.json", kValidScene);
    const fs::path pipe = dir_ / "pipe.png";
    ASSERT_EQ(mkfifo(pipe.c_str(), 0600), 0);
    Outcome run =
        halfway("render " + scene.string() + " --width 64 --height 36 --png " + pipe.string());
    EXPECT_EQ(run.code, 2) << run.err;
    EXPECT_NE(run.err.find("not a regular file"), std::string::npos) << run.err;
    EXPECT_TRUE(fs::is_fifo(pipe));
}

TEST_F(CliTest, MalformedJsonNamesLineAndColumn) {
    auto scene = write("bad.json", "{\n  \"camera\": {\"position\": [0, 0, 3],,\n}");
    Outcome run = halfway("render " + scene.string() + " --png " + png());
    EXPECT_EQ(run.code, 2);
    expectMessage(run, {"bad.json:2:"});
    expectNoOutput();
}

TEST_F(CliTest, UnknownKey) {
    std::string text = kValidScene;
    text.replace(text.find("\"lights\""), 0, "\"colour\": 1, ");
    Outcome run = halfway("render " + write("s.json", text).string() + " --png " + png());
    EXPECT_EQ(run.code, 2);
    expectMessage(run, {"s.json", "colour"});
    expectNoOutput();
}

TEST_F(CliTest, WrongType) {
    std::string text = kValidScene;
    text.replace(text.find("[1, 1, 1]"), 9, "\"white\"");
    Outcome run = halfway("render " + write("s.json", text).string() + " --png " + png());
    EXPECT_EQ(run.code, 2);
    expectMessage(run, {"s.json", "lights[0].color"});
    expectNoOutput();
}

TEST_F(CliTest, OutOfRangeValue) {
    std::string text = kValidScene;
    text.replace(text.find("\"target\""), 0, "\"fov_y\": 180, ");
    Outcome run = halfway("render " + write("s.json", text).string() + " --png " + png());
    EXPECT_EQ(run.code, 2);
    expectMessage(run, {"s.json", "camera.fov_y"});
    expectNoOutput();
}

TEST_F(CliTest, SixtyFiveLights) {
    std::string lights;
    for (int i = 0; i < 65; ++i)
        lights +=
            std::string(i ? "," : "") + R"({"position": [0, 1, 0], "color": [0.01, 0.01, 0.01]})";
    std::string text = kValidScene;
    std::size_t at = text.find("[{\"position\": [0, 1, 0]");
    text.replace(at, text.find("]", text.find("}]", at)) - at + 1, "[" + lights + "]");
    Outcome run = halfway("render " + write("s.json", text).string() + " --png " + png());
    EXPECT_EQ(run.code, 2);
    expectMessage(run, {"s.json", "lights"});
    expectNoOutput();
}

TEST_F(CliTest, MissingTexture) {
    std::string text = kValidScene;
    text.replace(text.find("\"size\": [4, 4]"), 14,
                 R"("size": [4, 4], "material": {"texture": {"file": "nowhere.png"}})");
    Outcome run = halfway("render " + write("s.json", text).string() + " --png " + png());
    EXPECT_EQ(run.code, 2);
    expectMessage(run, {"s.json", "nowhere.png"});
    expectNoOutput();
}

TEST_F(CliTest, CorruptTexture) {
    write("broken.png", "\x89PNG\r\n\x1a\n not really");
    std::string text = kValidScene;
    text.replace(text.find("\"size\": [4, 4]"), 14,
                 R"("size": [4, 4], "material": {"texture": {"file": "broken.png"}})");
    Outcome run = halfway("render " + write("s.json", text).string() + " --png " + png());
    EXPECT_EQ(run.code, 2);
    expectMessage(run, {"broken.png"});
    expectNoOutput();
}

// Quads that share a texture file decode it once: --verbose names each decoded source once, and
// a second encoding of the same file is a second upload of the one decode.
TEST_F(CliTest, SharedTextureIsDecodedOnce) {
    auto plain = write("plain.json", kValidScene);
    ASSERT_EQ(halfway("render " + plain.string() + " --width 8 --height 8 --png " +
                      (dir_ / "shared.png").string())
                  .code,
              0);
    std::string objects;
    for (int k = 0; k < 3; ++k)
        objects += std::string(k ? "," : "") + R"({"type": "quad", "center": [)" +
                   std::to_string(0.6 * (k - 1)) +
                   R"(, -0.5, 0], "normal": [0, 1, 0], "tangent": [1, 0, 0], "size": [0.5, 0.5],
          "material": {"texture": {"file": "shared.png", "encoding": ")" +
                   (k == 2 ? "linear" : "srgb") + R"("}}})";
    auto scene = write("s.json", R"({
  "camera": {"position": [0, 1, 3], "target": [0, -0.5, 0]},
  "lights": [{"position": [0, 1, 0], "color": [1, 1, 1]}],
  "objects": [)" + objects + "]}");
    Outcome run =
        halfway("render " + scene.string() + " --width 64 --height 36 --verbose --png " + png());
    ASSERT_EQ(run.code, 0) << run.err;
    EXPECT_NE(run.err.find("pass scene: 3 draws"), std::string::npos) << run.err;
    auto count = [&](const std::string& what) {
        int n = 0;
        for (auto at = run.err.find(what); at != std::string::npos; at = run.err.find(what, at + 1))
            ++n;
        return n;
    };
    EXPECT_EQ(count("texture decoded: "), 1) << run.err;
    EXPECT_EQ(count("texture decoded: " + (dir_ / "shared.png").string() + "\n"), 1) << run.err;
    EXPECT_EQ(count("texture: " + (dir_ / "shared.png").string() + " as "), 2) << run.err;
}

TEST_F(CliTest, MissingSceneFile) {
    Outcome run = halfway("render " + (dir_ / "absent.json").string() + " --png " + png());
    EXPECT_EQ(run.code, 2);
    expectMessage(run, {"absent.json"});
    expectNoOutput();
}

TEST_F(CliTest, UnwritableOutputPath) {
    auto scene = write("ok.json", kValidScene);
    Outcome run = halfway("render " + scene.string() + " --png " +
                          (dir_ / "no" / "such" / "out.png").string());
    EXPECT_EQ(run.code, 1);
    expectMessage(run, {"out.png"});
    EXPECT_FALSE(fs::exists(dir_ / "no"));
}

TEST_F(CliTest, ExistingOutputUntouchedOnFailure) {
    write("out.png", "previous");
    auto scene = write("bad.json", "{");
    Outcome run = halfway("render " + scene.string() + " --png " + png());
    EXPECT_EQ(run.code, 2);
    std::ifstream in(png());
    EXPECT_EQ(std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()),
              "previous");
}

TEST_F(CliTest, WidthZeroAndHuge) {
    auto scene = write("ok.json", kValidScene);
    Outcome zero = halfway("render " + scene.string() + " --width 0 --png " + png());
    EXPECT_EQ(zero.code, 2);
    expectMessage(zero, {"--width"});
    Outcome huge = halfway("render " + scene.string() + " --width 100000 --png " + png());
    EXPECT_EQ(huge.code, 2);
    expectMessage(huge, {"--width", "100000", "maxImageDimension2D"});
    expectNoOutput();
}

// Images that cannot fit in memory are refused before they are allocated, with a message that
// names the size, each image and the bytes (exit 1), never a bare std::bad_alloc. The child's
// address space is limited to 8 GiB, under what 16384×16384 with --png and --exr needs (16 GiB).
TEST_F(CliTest, ImagesTooLargeForMemoryNameWhatTheyNeed) {
    auto scene = write("ok.json", kValidScene);
    const std::string exr = (dir_ / "out.exr").string();
    auto limited = [&](const std::string& args) {
        const fs::path out = dir_ / "stdout.txt", err = dir_ / "stderr.txt";
        const std::string command = "ulimit -v 8388608 && " + std::string(HALFWAY_BINARY) + " " +
                                    args + " >" + out.string() + " 2>" + err.string();
        const int status = std::system(command.c_str());
        Outcome run{WIFEXITED(status) ? WEXITSTATUS(status) : -1, read(out), read(err)};
        fs::remove(out);
        fs::remove(err);
        return run;
    };
    Outcome render = limited("render " + scene.string() + " --width 16384 --height 16384 --png " +
                             png() + " --exr " + exr);
    EXPECT_EQ(render.code, 1) << render.err;
    expectMessage(render, {"--width 16384 --height 16384", "the display image (1 GiB",
                           "the float target (4 GiB", "need 16 GiB", "this process can have"});
    EXPECT_EQ(render.err.find("internal error"), std::string::npos) << render.err;
    EXPECT_FALSE(fs::exists(exr));
    expectNoOutput();

    Outcome compare = limited("compare " + scene.string() + " --width 16384 --height 16384");
    EXPECT_EQ(compare.code, 1) << compare.err;
    expectMessage(compare, {"--width 16384 --height 16384", "the CPU reference", "GiB"});
    EXPECT_EQ(compare.out, "");
}

TEST_F(CliTest, NoOutputRequested) {
    Outcome run = halfway("render " + write("ok.json", kValidScene).string());
    EXPECT_EQ(run.code, 2);
    expectMessage(run, {"--png", "--exr", "--timing"});
}

TEST_F(CliTest, UnknownOptionValue) {
    Outcome run = halfway("render " + write("ok.json", kValidScene).string() +
                          " --gamma sometimes --png " + png());
    EXPECT_EQ(run.code, 2);
    expectMessage(run, {"--gamma", "sometimes"});
    expectNoOutput();
}

TEST_F(CliTest, UnknownDevice) {
    Outcome run = halfway("render " + write("ok.json", kValidScene).string() +
                          " --device NoSuchGpu --png " + png());
    EXPECT_EQ(run.code, 3);
    expectMessage(run, {"NoSuchGpu"});
    expectNoOutput();
}

TEST_F(CliTest, DevicesListsLavapipe) {
    Outcome run = halfway("devices");
    EXPECT_EQ(run.code, 0) << run.err;
    EXPECT_NE(run.out.find("llvmpipe"), std::string::npos) << run.out;
    EXPECT_NE(run.out.find("usable"), std::string::npos) << run.out;
}

TEST_F(CliTest, EverySubcommandHasHelp) {
    for (const char* command : {"render", "devices"}) {
        Outcome run = halfway(std::string(command) + " --help");
        EXPECT_EQ(run.code, 0) << command;
        EXPECT_NE(run.out.find("Usage"), std::string::npos) << command << ": " << run.out;
    }
}

// --- outputs never write over inputs, and their names say their format ---

TEST_F(CliTest, RenderRefusesAnOutputThatIsTheSceneFile) {
    const auto scene = write("s.json", kValidScene);
    fs::create_symlink(scene, dir_ / "link.png");
    expectRefused(halfway("render " + scene.string() + " --png " + (dir_ / "link.png").string()),
                  {"--png", "link.png", "the scene file", "s.json"}, {{scene, kValidScene}});
    // Through `..`: a scene whose name happens to end in .exr.
    const auto named = write("scene.exr", kValidScene);
    fs::create_directories(dir_ / "sub");
    expectRefused(halfway("render " + named.string() + " --exr " +
                          (dir_ / "sub" / ".." / "scene.exr").string()),
                  {"--exr", "sub/../scene.exr", "the scene file"}, {{named, kValidScene}});
}

TEST_F(CliTest, RenderRefusesAnOutputThatIsATexture) {
    // A real PNG as the texture, so that a render that did not check would replace it.
    ASSERT_EQ(halfway("render " + write("plain.json", kValidScene).string() +
                      " --width 8 --height 8 --png " + (dir_ / "wood.png").string())
                  .code,
              0);
    const std::string wood = read(dir_ / "wood.png");
    const auto scene = texturedScene("s.json", "wood.png");
    fs::create_directories(dir_ / "sub");
    expectRefused(halfway("render " + scene.string() + " --width 8 --height 8 --png " +
                          (dir_ / "sub" / ".." / "wood.png").string()),
                  {"--png", "a texture of s.json", (dir_ / "wood.png").string()},
                  {{dir_ / "wood.png", wood}});
}

TEST_F(CliTest, RenderRefusesTwoOutputsThatAreOneFile) {
    const auto scene = write("s.json", kValidScene);
    write("out.png", "previous");
    fs::create_symlink("out.png", dir_ / "out.exr"); // relative, as `ln -s` makes it
    expectRefused(halfway("render " + scene.string() + " --width 8 --height 8 --png " + png() +
                          " --exr " + (dir_ / "out.exr").string()),
                  {"--exr", "out.exr", "--png", "out.png", "same file"},
                  {{dir_ / "out.png", "previous"}});
    EXPECT_TRUE(fs::is_symlink(dir_ / "out.exr"));
}

TEST_F(CliTest, CompareRefusesReportAndDiffOverItsInputsOrEachOther) {
    const auto scene = write("s.json", kValidScene);
    const std::string compare = "compare " + scene.string() + " --width 8 --height 8 ";
    expectRefused(halfway(compare + "--report " + scene.string()),
                  {"--report", "s.json", "the scene file"}, {{scene, kValidScene}});
    fs::create_symlink(scene, dir_ / "link.png");
    expectRefused(halfway(compare + "--diff " + (dir_ / "link.png").string()),
                  {"--diff", "link.png", "the scene file", "s.json"}, {{scene, kValidScene}});
    expectRefused(halfway(compare + "--report " + png() + " --diff " + png()),
                  {"--diff", "--report", "out.png", "same file"});
    expectNoOutput();
}

// Checked at start-up, before a window opens: these need no display.
TEST_F(CliTest, WindowRefusesAScreenshotOverItsInputs) {
    const auto scene = write("s.json", kValidScene);
    fs::create_symlink(scene, dir_ / "shot.png");
    expectRefused(halfway("window " + scene.string() + " --frames 1 --screenshot " +
                          (dir_ / "shot.png").string()),
                  {"--screenshot", "shot.png", "the scene file", "s.json"}, {{scene, kValidScene}});
    // FILE.exr also writes FILE.png: here the scene's texture.
    write("wood.png", "texture");
    const auto textured = texturedScene("t.json", "wood.png");
    expectRefused(halfway("window " + textured.string() + " --frames 1 --screenshot " +
                          (dir_ / "wood.exr").string()),
                  {"--screenshot", "wood.png", "a texture of t.json"},
                  {{dir_ / "wood.png", "texture"}});
    // And with --screenshot-exr, FILE.png's EXR.
    write("wood.exr", "texture");
    const auto exrScene = texturedScene("e.json", "wood.exr");
    expectRefused(halfway("window " + exrScene.string() +
                          " --frames 1 --screenshot-exr "
                          "--screenshot " +
                          (dir_ / "wood.png").string()),
                  {"--screenshot", "wood.exr", "a texture of e.json"},
                  {{dir_ / "wood.exr", "texture"}});
}

TEST_F(CliTest, GalleryRefusesAnOutThatIsAFileOrHoldsItsInputs) {
    write("notes.txt", "mine");
    expectRefused(halfway("gallery --out " + (dir_ / "notes.txt").string()),
                  {"--out", "notes.txt", "not a folder"}, {{dir_ / "notes.txt", "mine"}});
    // A scenes folder that is also the output folder, one of whose textures is named as a
    // sheet's index: the gallery would write over it.
    write("index.md", "texture");
    write("gamma_correction.json", kValidScene);
    write("linear_maps.json", kValidScene);
    texturedScene("advanced_lighting.json", "index.md");
    expectRefused(halfway("gallery --scenes " + dir_.string() + " --out " + dir_.string()),
                  {"--out", "index.md", "a texture of advanced_lighting.json"},
                  {{dir_ / "index.md", "texture"}});
}

TEST_F(CliTest, BenchRefusesAnOutThatIsAFileOrHoldsItsInputs) {
    write("notes.txt", "mine");
    expectRefused(halfway("bench --quick --out " + (dir_ / "notes.txt").string()),
                  {"--out", "notes.txt", "not a folder"}, {{dir_ / "notes.txt", "mine"}});
    const auto scene = write("results.csv", kValidScene);
    expectRefused(halfway("bench --quick --sizes 16x9 --frames 1 --scene " + scene.string() +
                          " --out " + dir_.string()),
                  {"--out", "results.csv", "the scene file"}, {{scene, kValidScene}});
    EXPECT_FALSE(fs::exists(dir_ / "report.md"));
}

TEST_F(CliTest, OutputExtensionsNameTheirFormat) {
    const auto scene = write("s.json", kValidScene);
    const std::string render = "render " + scene.string() + " --width 8 --height 8 ";
    expectRefused(halfway(render + "--png " + (dir_ / "out.jpg").string()),
                  {"--png", "out.jpg", ".png"});
    expectRefused(halfway(render + "--exr " + png()), {"--exr", "out.png", ".exr"});
    expectRefused(halfway(render + "--png " + (dir_ / "out").string()), {"--png", ".png"});
    expectRefused(halfway("compare " + scene.string() + " --diff " + (dir_ / "d.exr").string()),
                  {"--diff", "d.exr", ".png"});
    expectRefused(halfway("window " + scene.string() + " --frames 1 --screenshot " +
                          (dir_ / "shot.jpg").string()),
                  {"--screenshot", "shot.jpg", ".png or .exr"});
    expectNoOutput();
    EXPECT_FALSE(fs::exists(dir_ / "out.jpg"));
    // Any case will do.
    Outcome upper = halfway(render + "--png " + (dir_ / "OUT.PNG").string() + " --exr " +
                            (dir_ / "out.Exr").string());
    EXPECT_EQ(upper.code, 0) << upper.err;
    EXPECT_EQ(read(dir_ / "OUT.PNG").substr(1, 3), "PNG");
    EXPECT_EQ(read(dir_ / "out.Exr").substr(0, 4), "\x76\x2f\x31\x01"); // OpenEXR's magic
}

// --- the version and the bare command ---

TEST_F(CliTest, VersionNamesTheCommitAndWhatItWasBuiltAgainst) {
    Outcome run = halfway("--version");
    ASSERT_EQ(run.code, 0) << run.err;
    EXPECT_EQ(run.err, "");
    EXPECT_TRUE(std::regex_search(
        run.out, std::regex(R"(^halfway \d+\.\d+\.\d+ \(commit ([0-9a-f]{7,}|unknown)\)\n)")))
        << run.out;
    const std::uint32_t v = VK_HEADER_VERSION_COMPLETE;
    EXPECT_NE(run.out.find("Vulkan headers " + std::to_string(VK_API_VERSION_MAJOR(v)) + "." +
                           std::to_string(VK_API_VERSION_MINOR(v)) + "." +
                           std::to_string(VK_API_VERSION_PATCH(v)) + "\n"),
              std::string::npos)
        << run.out;
    EXPECT_TRUE(std::regex_search(run.out, std::regex(R"(\nSPIRV-Tools v?\d+\.\d+)"))) << run.out;
    EXPECT_TRUE(std::regex_search(run.out, std::regex(R"(\nglslang \d+\.\d+\.\d+)"))) << run.out;
}

TEST_F(CliTest, BareCommandPrintsTheUsage) {
    Outcome run = halfway("");
    EXPECT_EQ(run.code, 2);
    EXPECT_NE(run.out.find("Usage"), std::string::npos) << run.out;
    for (const char* command :
         {"render", "compare", "validate", "gallery", "bench", "window", "devices"})
        EXPECT_NE(run.out.find(std::string("\n  ") + command), std::string::npos)
            << command << " missing from:\n"
            << run.out;
}

} // namespace
