// A learner's shader, run as a learner runs it (`halfway render --fragment ...`): shaders in
// LearnOpenGL's dialect and in halfway's own equal the built-in render code for code (within one),
// fed by name whatever the declaration order; a bad shader is a one-line-per-problem error that
// names the file and line; NaN is counted; a frame that never ends is given up on.
#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <ostream>
#include <regex>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include "image/image.h"
#include "run_halfway.h"

namespace {

namespace fs = std::filesystem;

using halfway::image::Image8;
using halfway::test::Outcome;
using halfway::test::runHalfway;

const std::string kSize = " --width 320 --height 180";

std::string scene(const std::string& name) {
    return std::string(HALFWAY_SOURCE) + "/scenes/" + name + ".json";
}
std::string shader(const std::string& name) {
    return std::string(HALFWAY_SOURCE) + "/tests/data/shaders/" + name;
}
std::string library(const std::string& name) {
    return std::string(HALFWAY_SOURCE) + "/shaders/" + name;
}

int maxCodeDifference(const Image8& a, const Image8& b) {
    EXPECT_EQ(a.width, b.width);
    EXPECT_EQ(a.height, b.height);
    int worst = 0;
    for (std::size_t i = 0; i < a.rgba.size() && i < b.rgba.size(); ++i)
        if (i % 4 != 3) worst = std::max(worst, std::abs(int(a.rgba[i]) - int(b.rgba[i])));
    return worst;
}

struct Case {
    std::string name, scene, shaders, settings;
};
void PrintTo(const Case& c, std::ostream* out) {
    *out << c.name;
}

class YourShaderTest : public halfway::test::ScratchTest,
                       public ::testing::WithParamInterface<Case> {};

// Each shader against halfway's forward.frag under the same settings.
TEST_P(YourShaderTest, EqualsTheBuiltInRender) {
    const Case& c = GetParam();
    const fs::path mine = dir_ / "mine.png", builtin = dir_ / "builtin.png";
    const Outcome a = runHalfway("render " + scene(c.scene) + kSize + " " + c.settings + " " +
                                 c.shaders + " --png " + mine.string());
    ASSERT_EQ(a.code, 0) << a.err;
    const Outcome b = runHalfway("render " + scene(c.scene) + kSize + " " + c.settings + " --png " +
                                 builtin.string());
    ASSERT_EQ(b.code, 0) << b.err;
    EXPECT_LE(maxCodeDifference(halfway::image::readPng(mine), halfway::image::readPng(builtin)),
              1);
}

INSTANTIATE_TEST_SUITE_P(
    Shaders, YourShaderTest,
    ::testing::Values(
        Case{"LearnOpenGLBlinnAlone", "advanced_lighting", "--fragment " + shader("blinn_phong.fs"),
             "--specular blinn-phong"},
        Case{"LearnOpenGLPhongAlone", "advanced_lighting", "--fragment " + shader("blinn_phong.fs"),
             "--specular phong --shininess 8"},
        Case{"LearnOpenGLPhongLowExponent", "advanced_lighting",
             "--fragment " + shader("blinn_phong.fs"), "--specular phong --shininess 1"},
        Case{"LearnOpenGLBothStages", "advanced_lighting",
             "--vertex " + shader("lecture.vs") + " --fragment " + shader("blinn_phong.fs"),
             "--specular blinn-phong"},
        Case{"LearnOpenGLGammaOn", "gamma_correction",
             "--vertex " + shader("lecture.vs") + " --fragment " + shader("gamma.fs"),
             "--gamma shader --transfer power --gamma-value 2.2 --attenuation inverse-square "
             "--texture-decode hardware"},
        Case{"LearnOpenGLGammaOff", "gamma_correction",
             "--vertex " + shader("lecture.vs") + " --fragment " + shader("gamma.fs"),
             "--gamma off --attenuation inverse --texture-decode none"},
        Case{"HalfwayDialectSrgb", "gamma_correction", "--vertex " + shader("lecture.vs"), ""},
        Case{"HalfwayDialectShaderEncodes", "gamma_correction",
             "--fragment " + library("halfway.frag"), "--gamma shader --texture-decode shader"},
        Case{"HalfwayDialectCompute", "gamma_correction", "--fragment " + library("halfway.frag"),
             "--gamma compute --attenuation inverse"},
        Case{"HalfwayDialectAdvanced", "advanced_lighting", "--fragment " + library("halfway.frag"),
             "--specular phong --shininess 0.5"},
        Case{"ConstantPhong", "advanced_lighting", "--fragment " + shader("blinn_constant.fs"),
             "--specular phong --shininess 4"},
        Case{"ConstantBlinn", "advanced_lighting", "--fragment " + shader("blinn_constant.fs"),
             "--specular blinn-phong --shininess 16"},
        // The maps by their names, the tangent frame as halfway's TBN or the learner's own.
        Case{"NormalMapping", "linear_maps", "--fragment " + shader("normal_mapping.fs"), ""},
        Case{"NormalMappingPhong", "linear_maps", "--fragment " + shader("normal_mapping.fs"),
             "--specular phong --shininess 8"},
        Case{"NormalMappingDecodedAsSrgb", "linear_maps",
             "--vertex " + shader("normal_mapping.vs") + " --fragment " +
                 shader("normal_mapping.fs"),
             "--map-decode srgb"},
        Case{"NormalMappingMapsOff", "linear_maps", "--fragment " + shader("normal_mapping.fs"),
             "--maps off"},
        Case{"NormalMappingWithoutMaps", "gamma_correction",
             "--fragment " + shader("normal_mapping.fs"), ""}),
    [](const ::testing::TestParamInfo<Case>& info) { return info.param.name; });

// Every name `halfway shader-names` prints has its row in docs/your-shader.md's table.
TEST(ShaderNamesTest, EveryNameIsDocumented) {
    const Outcome o = runHalfway("shader-names");
    ASSERT_EQ(o.code, 0) << o.err;
    std::ifstream in(std::string(HALFWAY_SOURCE) + "/docs/your-shader.md");
    const std::string doc((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    std::istringstream lines(o.out);
    int names = 0;
    for (std::string line; std::getline(lines, line);) {
        // A row: two spaces, the type, the name ("  vec3 viewPos   the camera's ...").
        std::istringstream row(line);
        std::string type, name;
        if (line.rfind("  ", 0) != 0 || !(row >> type >> name) || name.front() == '(' ||
            type == "vec4")
            continue;
        ++names;
        const std::regex documented("\\|[^|\\n]*`" + name + "(\\[N\\])?`[^|\\n]*\\|");
        EXPECT_TRUE(std::regex_search(doc, documented)) << name << " is not in the table";
    }
    EXPECT_GE(names, 30);
}

class BadShaderTest : public halfway::test::ScratchTest {
  protected:
    // Renders with `source` as the fragment shader; the outcome, and that no PNG was written.
    Outcome renderWith(const std::string& source, const std::string& extra = "",
                       const std::string& size = kSize) {
        const fs::path file = write("bad.frag", source);
        const fs::path png = dir_ / "out.png";
        Outcome o = runHalfway("render " + scene("advanced_lighting") + size + " --fragment " +
                               file.string() + " " + extra + " --png " + png.string());
        EXPECT_FALSE(fs::exists(png)) << "an output was written";
        return o;
    }
    std::string at(int line) const {
        return (dir_ / "bad.frag").string() + ":" + std::to_string(line) + ": ";
    }
};

const std::string kHeader = "#version 330 core\nout vec4 FragColor;\nin vec2 TexCoords;\n";

// glslang stops a stage at its first error (docs/your-shader.md); each stage's is reported.
TEST_F(BadShaderTest, EveryStagesCompileErrorWithItsLine) {
    const fs::path vertex =
        write("bad.vert", "#version 330 core\nlayout (location = 0) in vec3 aPos;\n"
                          "void main() {\n    gl_Position = vec4(aPos, w);\n}\n");
    const Outcome o =
        renderWith(kHeader + "void main() {\n    FragColor = vec4(missing, 1.0);\n}\n",
                   "--vertex " + vertex.string());
    EXPECT_EQ(o.code, 2);
    EXPECT_NE(o.err.find("halfway: " + vertex.string() + ":4: 'w' : undeclared identifier"),
              std::string::npos)
        << o.err;
    EXPECT_NE(o.err.find("halfway: " + at(5) + "'missing' : undeclared identifier"),
              std::string::npos)
        << o.err;
}

TEST_F(BadShaderTest, UnknownUniformNamesItsLineAndTheKnownNames) {
    const Outcome o =
        renderWith(kHeader + "uniform vec3 lightDirection;\n"
                             "void main() { FragColor = vec4(lightDirection, 1.0); }\n");
    EXPECT_EQ(o.code, 2);
    EXPECT_NE(o.err.find(at(4) + "uniform `lightDirection` is not a name halfway feeds"),
              std::string::npos)
        << o.err;
    EXPECT_NE(o.err.find("viewPos, lightPos, lightColor"), std::string::npos) << o.err;
}

TEST_F(BadShaderTest, TypeOrArraySizeThatDoesNotFit) {
    const Outcome o = renderWith(
        kHeader + "uniform vec4 viewPos;\nuniform vec3 lightPositions[65];\n"
                  "void main() { FragColor = viewPos + vec4(lightPositions[64], 0); }\n");
    EXPECT_EQ(o.code, 2);
    EXPECT_NE(o.err.find(at(4) + "uniform `viewPos` is vec4, halfway feeds it as vec3"),
              std::string::npos)
        << o.err;
    EXPECT_NE(o.err.find(at(5) + "uniform `lightPositions` is vec3[65]"), std::string::npos)
        << o.err;
}

TEST_F(BadShaderTest, TwoSamplersAndAWrongOutput) {
    const Outcome o = renderWith("#version 330 core\nout vec3 color;\nin vec2 TexCoords;\n"
                                 "uniform sampler2D a;\nuniform sampler2D b;\n"
                                 "void main() { color = texture(a, TexCoords).rgb + "
                                 "texture(b, TexCoords).rgb; }\n");
    EXPECT_EQ(o.code, 2);
    EXPECT_NE(o.err.find(at(5) + "a second sampler `b`"), std::string::npos) << o.err;
    EXPECT_NE(o.err.find(at(2) + "output `color` is vec3"), std::string::npos) << o.err;
}

TEST_F(BadShaderTest, TwoSamplersForOneMap) {
    const Outcome o =
        renderWith("#version 330 core\nout vec4 FragColor;\nin vec2 TexCoords;\n"
                   "uniform sampler2D normalMap;\nuniform sampler2D texture_normal1;\n"
                   "void main() { FragColor = texture(normalMap, TexCoords) + "
                   "texture(texture_normal1, TexCoords); }\n");
    EXPECT_EQ(o.code, 2);
    EXPECT_NE(o.err.find(at(5) + "a second sampler `texture_normal1` for the map `normalMap`"),
              std::string::npos)
        << o.err;
}

TEST_F(BadShaderTest, AnInputHalfwayDoesNotWrite) {
    const Outcome o = renderWith("#version 330 core\nout vec4 FragColor;\nin vec3 Color;\n"
                                 "void main() { FragColor = vec4(Color, 1.0); }\n");
    EXPECT_EQ(o.code, 2);
    EXPECT_NE(o.err.find(at(3) + "input `Color` is not a name halfway feeds"), std::string::npos)
        << o.err;
    EXPECT_NE(o.err.find("FragPos, Normal, TexCoords"), std::string::npos) << o.err;
}

TEST_F(BadShaderTest, NanIsCountedWithOnePixel) {
    // NaN where TexCoords.x > 5: the right half of the floor.
    const std::string source =
        kHeader + "void main() { FragColor = vec4(vec3(sqrt(5.0 - TexCoords.x)), 1.0); }\n";
    const fs::path file = write("nan.frag", source);
    const Outcome render =
        runHalfway("render " + scene("advanced_lighting") + kSize + " --fragment " + file.string() +
                   " --png " + (dir_ / "nan.png").string());
    EXPECT_EQ(render.code, 0) << render.err;
    EXPECT_NE(render.err.find("pixels are NaN or infinite, e.g. ("), std::string::npos)
        << render.err;
    const Outcome compare = runHalfway("compare " + scene("advanced_lighting") + kSize +
                                       " --fragment " + file.string());
    EXPECT_EQ(compare.code, 4) << compare.err;
    EXPECT_NE(compare.out.find("pixels are NaN or infinite, e.g. ("), std::string::npos)
        << compare.out;
}

TEST_F(BadShaderTest, AFrameThatNeverEndsIsGivenUpOn) {
    // Every pixel runs as long as the driver lets it (lavapipe stops a loop after 65535 turns):
    // seconds a frame, past the timeout.
    const std::string source = kHeader + "uniform float shininess;\n"
                                         "void main() {\n    float x = TexCoords.x;\n"
                                         "    while (x > -1.0) x = sin(x * shininess + 0.5);\n"
                                         "    FragColor = vec4(x);\n}\n";
    const auto start = std::chrono::steady_clock::now();
    const Outcome o = renderWith(source, "--timeout 0.5", " --width 1280 --height 720");
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    EXPECT_EQ(o.code, 6) << o.err;
    EXPECT_NE(o.err.find("the shader " + (dir_ / "bad.frag").string() +
                         " did not finish a frame within 0.5 s"),
              std::string::npos)
        << o.err;
    EXPECT_LT(seconds, 15) << "the exit waited for the frame";
}

TEST_F(BadShaderTest, ValidateChecksGlslAsTheRendererDoes) {
    const fs::path good =
        write("good.fs", kHeader + "uniform vec3 viewPos;\n"
                                   "void main() { FragColor = vec4(viewPos, 1); }\n");
    const Outcome ok = runHalfway("validate " + good.string() + " " + shader("lecture.vs") + " " +
                                  library("halfway.frag"));
    EXPECT_EQ(ok.code, 0) << ok.err;
    EXPECT_NE(ok.out.find("3 modules, 3 OK"), std::string::npos) << ok.out;
    const fs::path bad = write("bad.glsl", kHeader + "uniform vec3 eye;\n"
                                                     "void main() { FragColor = vec4(eye, 1); }\n");
    const Outcome named = runHalfway("validate --fragment " + bad.string());
    EXPECT_EQ(named.code, 2);
    EXPECT_NE(named.err.find(bad.string() + ":4: uniform `eye` is not a name halfway feeds"),
              std::string::npos)
        << named.err;
    const fs::path broken = write("broken.frag", kHeader + "void main() { FragColor = 1; }\n");
    const Outcome compile = runHalfway("validate " + broken.string());
    EXPECT_EQ(compile.code, 2);
    EXPECT_NE(compile.err.find(broken.string() + ":4: "), std::string::npos) << compile.err;
}

TEST(ShaderNames, EveryNameIsPrinted) {
    const Outcome o = runHalfway("shader-names");
    ASSERT_EQ(o.code, 0) << o.err;
    for (const char* name : {"aPos", "aNormal", "aTexCoords", "FragPos", "Normal", "TexCoords",
                             "viewPos", "lightPos", "lightColor", "lightPositions", "lightColors",
                             "shininess", "blinn", "gamma", "model", "view", "projection"})
        EXPECT_NE(o.out.find(std::string(" ") + name + " "), std::string::npos) << name;
    EXPECT_EQ(runHalfway("validate --names").out, o.out);
}

} // namespace
