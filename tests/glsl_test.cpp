// The run-time GLSL compiler: LearnOpenGL-style stages compile unchanged and share one layout,
// messages are "FILE:LINE: message" lines that point into the learner's file (or the included
// one), #include resolves beside the file and in the system folders, stages by extension.
#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <unistd.h>

#include <gtest/gtest.h>

#include "base/error.h"
#include "shader/glsl.h"
#include "shader/reflect.h"

namespace {

namespace fs = std::filesystem;
using halfway::Error;
using halfway::ExitCode;
using namespace halfway::shader;

// The lecture's pair in LearnOpenGL's dialect: loose uniforms, an interface block, no layouts
// but the vertex inputs'.
const std::string kVertex = R"(#version 330 core
layout (location = 0) in vec3 aPos;
layout (location = 1) in vec3 aNormal;
layout (location = 2) in vec2 aTexCoords;

out VS_OUT {
    vec3 FragPos;
    vec3 Normal;
    vec2 TexCoords;
} vs_out;

uniform mat4 projection;
uniform mat4 view;

void main()
{
    vs_out.FragPos = aPos;
    vs_out.Normal = aNormal;
    vs_out.TexCoords = aTexCoords;
    gl_Position = projection * view * vec4(aPos, 1.0);
}
)";

const std::string kFragment = R"(#version 330 core
out vec4 FragColor;

in VS_OUT {
    vec3 FragPos;
    vec3 Normal;
    vec2 TexCoords;
} fs_in;

uniform sampler2D floorTexture;
uniform vec3 lightPos;
uniform vec3 viewPos;
uniform bool blinn;

void main()
{
    vec3 color = texture(floorTexture, fs_in.TexCoords).rgb;
    vec3 lightDir = normalize(lightPos - fs_in.FragPos);
    vec3 normal = normalize(fs_in.Normal);
    vec3 viewDir = normalize(viewPos - fs_in.FragPos);
    float spec = 0.0;
    if (blinn) {
        vec3 halfwayDir = normalize(lightDir + viewDir);
        spec = pow(max(dot(normal, halfwayDir), 0.0), 32.0);
    } else {
        vec3 reflectDir = reflect(-lightDir, normal);
        spec = pow(max(dot(viewDir, reflectDir), 0.0), 8.0);
    }
    float diff = max(dot(lightDir, normal), 0.0);
    FragColor = vec4(0.05 * color + diff * color + vec3(0.3) * spec, 1.0);
}
)";

GlslSource vertex(std::string text, fs::path path = "blinn.vs") {
    return {.stage = GlslStage::Vertex, .path = std::move(path), .text = std::move(text)};
}
GlslSource fragment(std::string text, fs::path path = "blinn.fs") {
    return {.stage = GlslStage::Fragment, .path = std::move(path), .text = std::move(text)};
}

// The message of the Error(BadInput) compiling `stages` throws; fails the test without one.
std::string compileError(const std::vector<GlslSource>& stages, const GlslOptions& options = {}) {
    try {
        compileGlsl(stages, options);
    } catch (const Error& e) {
        EXPECT_EQ(e.code(), ExitCode::BadInput) << e.what();
        return e.what();
    }
    ADD_FAILURE() << "no error";
    return "";
}

std::vector<std::string> linesOf(const std::string& text) {
    std::vector<std::string> lines;
    std::istringstream in(text);
    for (std::string line; std::getline(in, line);)
        lines.push_back(line);
    return lines;
}

// No glslang wording that is not about the learner's code.
void expectOnlyMessages(const std::string& message) {
    EXPECT_EQ(message.find("ERROR:"), std::string::npos) << message;
    EXPECT_EQ(message.find("compilation errors"), std::string::npos) << message;
    EXPECT_EQ(message.find("No code generated"), std::string::npos) << message;
}

class GlslTest : public ::testing::Test {
  protected:
    void SetUp() override {
        dir_ = fs::temp_directory_path() /
               ("halfway_glsl_test_" + std::to_string(::getpid()) + "_" +
                ::testing::UnitTest::GetInstance()->current_test_info()->name());
        fs::create_directories(dir_);
    }
    void TearDown() override { fs::remove_all(dir_); }

    fs::path write(const fs::path& relative, const std::string& text) const {
        const fs::path file = dir_ / relative;
        fs::create_directories(file.parent_path());
        std::ofstream(file, std::ios::binary) << text;
        return file;
    }

    fs::path dir_;
};

TEST_F(GlslTest, LearnOpenGlPairCompiles) {
    GlslTimes times;
    const std::vector<GlslModule> modules =
        compileGlsl(std::vector{vertex(kVertex), fragment(kFragment)}, {}, &times);
    ASSERT_EQ(modules.size(), 2u);
    EXPECT_EQ(modules[0].stage, GlslStage::Vertex);
    EXPECT_EQ(modules[1].stage, GlslStage::Fragment);
    for (const GlslModule& module : modules)
        EXPECT_EQ(validate(module.words), "");
    EXPECT_GT(times.milliseconds, 0.0);
    EXPECT_GT(times.validateMilliseconds, 0.0);
}

// One program: the vertex stage's projection and view and the fragment stage's lightPos,
// viewPos and blinn are one gl_DefaultUniformBlock at one set and binding in both modules, and
// the sampler has a binding of its own; the varyings meet at the same locations.
TEST_F(GlslTest, StagesShareTheDefaultBlockAndTheirVaryings) {
    const std::vector<GlslModule> modules =
        compileGlsl(std::vector{vertex(kVertex), fragment(kFragment)});
    ASSERT_EQ(modules.size(), 2u);
    const Interface vs = reflect(modules[0].words, "blinn.vs");
    const Interface fs = reflect(modules[1].words, "blinn.fs");
    ASSERT_EQ(vs.entryPoints.size(), 1u);
    EXPECT_EQ(vs.entryPoints[0].stage, Stage::Vertex);
    ASSERT_EQ(fs.entryPoints.size(), 1u);
    EXPECT_EQ(fs.entryPoints[0].stage, Stage::Fragment);

    ASSERT_EQ(vs.bindings.size(), 1u);
    const Binding block = vs.bindings[0];
    EXPECT_EQ(block.type, DescriptorType::UniformBuffer);
    ASSERT_EQ(fs.bindings.size(), 2u);
    EXPECT_NE(std::find(fs.bindings.begin(), fs.bindings.end(), block), fs.bindings.end())
        << "the fragment stage's default block is not at set " << block.set << " binding "
        << block.binding;
    const auto sampler = std::find_if(fs.bindings.begin(), fs.bindings.end(), [](const Binding& b) {
        return b.type == DescriptorType::CombinedImageSampler;
    });
    ASSERT_NE(sampler, fs.bindings.end());
    EXPECT_FALSE(sampler->set == block.set && sampler->binding == block.binding);

    EXPECT_EQ(vs.inputs, (std::vector<Located>{
                             {0, Scalar::Float, 3}, {1, Scalar::Float, 3}, {2, Scalar::Float, 2}}));
    EXPECT_EQ(vs.outputs, fs.inputs);
    EXPECT_EQ(fs.outputs, (std::vector<Located>{{0, Scalar::Float, 4}}));
}

// Mapped across the stages, not each on its own: the fragment stage reads only the second of
// the vertex stage's outputs, which must still meet it at its location; each stage's own sampler
// gets a binding the other stage does not use.
TEST_F(GlslTest, MappingMatchesStagesByName) {
    const std::string vs = R"(#version 330 core
layout (location = 0) in vec3 aPos;
out vec2 uv;
out vec3 tint;
uniform sampler2D heightMap;
uniform mat4 model;
void main() {
    uv = aPos.xy;
    tint = aPos;
    gl_Position = model * vec4(aPos + texture(heightMap, aPos.xy).rgb, 1.0);
}
)";
    const std::string fs = R"(#version 330 core
in vec3 tint;
out vec4 FragColor;
uniform sampler2D floorTexture;
uniform float strength;
void main() { FragColor = vec4(tint * strength, 1.0) * texture(floorTexture, tint.xy); }
)";
    const std::vector<GlslModule> modules = compileGlsl(std::vector{vertex(vs), fragment(fs)});
    const Interface v = reflect(modules[0].words, "vs");
    const Interface f = reflect(modules[1].words, "fs");
    ASSERT_EQ(f.inputs.size(), 1u);
    EXPECT_EQ(f.inputs[0].components, 3u);
    EXPECT_NE(std::find(v.outputs.begin(), v.outputs.end(), f.inputs[0]), v.outputs.end());

    const auto samplerOf = [](const Interface& i) {
        return *std::find_if(i.bindings.begin(), i.bindings.end(), [](const Binding& b) {
            return b.type == DescriptorType::CombinedImageSampler;
        });
    };
    const Binding vsSampler = samplerOf(v), fsSampler = samplerOf(f);
    EXPECT_FALSE(vsSampler.set == fsSampler.set && vsSampler.binding == fsSampler.binding);
}

// Line 7 of the learner's file, with the include preamble in front of it.
TEST_F(GlslTest, SyntaxErrorNamesTheFileAndLine) {
    const std::string text = "#version 330 core\n"
                             "out vec4 FragColor;\n"
                             "uniform vec3 lightPos;\n"
                             "\n"
                             "void main()\n"
                             "{\n"
                             "    vec3 x = ;\n"
                             "    FragColor = vec4(lightPos, 1.0);\n"
                             "}\n";
    const std::string message = compileError({fragment(text, "shaders/blinn.fs")});
    EXPECT_EQ(message.rfind("shaders/blinn.fs:7: ", 0), 0u) << message;
    EXPECT_NE(message.find("syntax error"), std::string::npos) << message;
    EXPECT_EQ(linesOf(message).size(), 1u) << message;
    expectOnlyMessages(message);
}

// One error in each stage: a line each, with its file and line, in the stages' order (and
// after the fragment stage's the errors glslang's cascading mode finds follow from it).
TEST_F(GlslTest, AnErrorInEachStageGivesALineEach) {
    const std::string vs = "#version 330 core\n"
                           "layout (location = 0) in vec3 aPos;\n"
                           "void main()\n"
                           "{\n"
                           "    gl_Position = vec4(aPos * undeclaredOne, 1.0);\n"
                           "}\n";
    const std::string fs = "#version 330 core\n"
                           "out vec4 FragColor;\n"
                           "void main()\n"
                           "{\n"
                           "    float b = 1.0;\n"
                           "\n"
                           "    FragColor = vec4(b, undeclaredTwo);\n"
                           "}\n";
    const std::string message = compileError({vertex(vs), fragment(fs)});
    const std::vector<std::string> lines = linesOf(message);
    ASSERT_GE(lines.size(), 2u) << message;
    EXPECT_EQ(lines[0].rfind("blinn.vs:5: ", 0), 0u) << message;
    EXPECT_NE(lines[0].find("undeclaredOne"), std::string::npos) << message;
    EXPECT_EQ(lines[1].rfind("blinn.fs:7: ", 0), 0u) << message;
    EXPECT_NE(lines[1].find("undeclaredTwo"), std::string::npos) << message;
    expectOnlyMessages(message);
}

// glslang ends a stage at its first error; its cascading mode, run in a child process, reports
// every one. glslang's "compilation terminated" is not passed on.
TEST_F(GlslTest, EveryErrorOfAStage) {
    const std::string text = "#version 330 core\n"
                             "out vec4 FragColor;\n"
                             "void main()\n"
                             "{\n"
                             "    float a = undeclaredOne;\n"
                             "    float c = undeclaredTwo;\n"
                             "    FragColor = vec4(a, c, 1.0, 1.0);\n";
    const std::string message = compileError({fragment(text)});
    const std::vector<std::string> lines = linesOf(message);
    ASSERT_GE(lines.size(), 2u) << message;
    EXPECT_EQ(lines[0].rfind("blinn.fs:5: 'undeclaredOne' : undeclared identifier", 0), 0u)
        << message;
    EXPECT_EQ(lines[1].rfind("blinn.fs:6: 'undeclaredTwo' : undeclared identifier", 0), 0u)
        << message;
    EXPECT_EQ(message.find("terminated"), std::string::npos) << message;
}

// glslang 12's cascading mode crashes on a name used before its uniform declares it (a null
// dereference in its error recovery): the child that runs it dies, and the stage's first error
// is reported as glslang's own mode gives it.
TEST_F(GlslTest, ACrashInTheCascadingModeLeavesTheFirstError) {
    const std::string text = "#version 330 core\n"
                             "out vec4 FragColor;\n"
                             "float g = lightPos;\n"
                             "uniform vec3 lightPos;\n"
                             "void main() { FragColor = vec4(g); }\n";
    const std::string message = compileError({fragment(text)});
    ASSERT_EQ(linesOf(message).size(), 1u) << message;
    EXPECT_EQ(message.rfind("blinn.fs:3: 'lightPos' : undeclared identifier", 0), 0u) << message;
}

// Errors of both stages, errors before warnings.
TEST_F(GlslTest, ErrorsOfEveryStageComeFirst) {
    const std::string vs = "#version 330 core\n"
                           "void main() { gl_Position = vec4(missingInVertex); }\n";
    const std::string fs = "#version 330 core\n"
                           "#extension GL_HALFWAY_no_such_thing : enable\n"
                           "out vec4 FragColor;\n"
                           "void main() { FragColor = vec4(missingInFragment); }\n";
    const std::vector<std::string> lines = linesOf(compileError({vertex(vs), fragment(fs)}));
    ASSERT_GE(lines.size(), 3u);
    EXPECT_EQ(lines.front().rfind("blinn.vs:2: ", 0), 0u) << lines.front();
    EXPECT_EQ(lines.back().rfind("blinn.fs:2: ", 0), 0u) << lines.back();
    EXPECT_NE(lines.back().find("GL_HALFWAY_no_such_thing"), std::string::npos) << lines.back();
    EXPECT_TRUE(std::any_of(lines.begin(), lines.end(), [](const std::string& line) {
        return line.starts_with("blinn.fs:4: ") && line.find("missingInFragment") != line.npos;
    }));
}

TEST_F(GlslTest, WarningsOfASuccessfulCompile) {
    const std::string fs = "#version 330 core\n"
                           "#extension GL_HALFWAY_no_such_thing : enable\n"
                           "out vec4 FragColor;\n"
                           "void main() { FragColor = vec4(1.0); }\n";
    std::vector<std::string> warnings;
    const std::vector<GlslSource> stages = {fragment(fs)};
    compileGlsl(stages, {}, nullptr, &warnings);
    ASSERT_EQ(warnings.size(), 1u);
    EXPECT_EQ(warnings[0].rfind("blinn.fs:2: ", 0), 0u) << warnings[0];
}

// The varyings disagree: a link error, named by both stages' files.
TEST_F(GlslTest, LinkErrorNamesTheStagesFiles) {
    const std::string vs = "#version 330 core\n"
                           "out vec3 shade;\n"
                           "void main() { shade = vec3(1.0); gl_Position = vec4(0.0); }\n";
    const std::string fs = "#version 330 core\n"
                           "in vec4 shade;\n"
                           "out vec4 FragColor;\n"
                           "void main() { FragColor = shade; }\n";
    const std::string message = compileError({vertex(vs), fragment(fs)});
    EXPECT_EQ(message.rfind("blinn.vs, blinn.fs: ", 0), 0u) << message;
    EXPECT_NE(message.find("shade"), std::string::npos) << message;
    EXPECT_EQ(linesOf(message).size(), 1u) << message;
    expectOnlyMessages(message);
}

TEST_F(GlslTest, MissingMainIsNamed) {
    const std::string message = compileError(
        {fragment("#version 330 core\nout vec4 c;\nvoid notMain() { c = vec4(1.0); }\n")});
    EXPECT_EQ(message.rfind("blinn.fs: ", 0), 0u) << message;
    EXPECT_NE(message.find("entry point"), std::string::npos) << message;
}

TEST_F(GlslTest, EmptyFileIsOneLineNamingIt) {
    for (const std::string text : {"", " \n\t\r\n"}) {
        const std::string message = compileError({fragment(text, "empty.fs")});
        EXPECT_EQ(message.rfind("empty.fs: ", 0), 0u) << message;
        EXPECT_EQ(linesOf(message).size(), 1u) << message;
    }
}

TEST_F(GlslTest, TwoStagesOfOneKindAreRefused) {
    const std::string message =
        compileError({fragment(kFragment, "a.fs"), fragment(kFragment, "b.fs")});
    EXPECT_EQ(message.rfind("a.fs, b.fs: ", 0), 0u) << message;
}

TEST_F(GlslTest, LocalIncludeResolvesBesideTheIncludingFile) {
    // The system folder's common.glsl does not compile: it must not be the one taken.
    write("system/common.glsl", "this is not GLSL\n");
    write("shaders/common.glsl", "vec3 tinted(vec3 c) { return c * 0.5; }\n");
    const fs::path main =
        write("shaders/main.fs", "#version 330 core\n"
                                 "#include \"common.glsl\"\n"
                                 "out vec4 FragColor;\n"
                                 "void main() { FragColor = vec4(tinted(vec3(1.0)), 1.0); }\n");
    const std::vector<GlslModule> modules =
        compileGlsl(std::vector{readGlsl(main)}, {.systemIncludes = {dir_ / "system"}});
    ASSERT_EQ(modules.size(), 1u);
    EXPECT_EQ(validate(modules[0].words), "");
}

// <name> in the system folders; "name" there too when it is not beside the file.
TEST_F(GlslTest, SystemIncludeResolvesInTheSystemFolders) {
    write("system/halfway.glsl", "float halfwayTerm(float x) { return x * x; }\n");
    write("other/extra.glsl", "float extraTerm(float x) { return x + 1.0; }\n");
    const fs::path main = write("shaders/main.fs", "#version 330 core\n"
                                                   "#include <halfway.glsl>\n"
                                                   "#include \"extra.glsl\"\n"
                                                   "out vec4 FragColor;\n"
                                                   "void main() {\n"
                                                   "    float v = halfwayTerm(extraTerm(0.5));\n"
                                                   "    FragColor = vec4(v);\n"
                                                   "}\n");
    const std::vector<GlslModule> modules = compileGlsl(
        std::vector{readGlsl(main)}, {.systemIncludes = {dir_ / "system", dir_ / "other"}});
    ASSERT_EQ(modules.size(), 1u);
    // <name> does not look beside the file.
    write("shaders/beside.glsl", "float besideTerm() { return 1.0; }\n");
    const fs::path angled = write("shaders/angled.fs", "#version 330 core\n"
                                                       "#include <beside.glsl>\n"
                                                       "out vec4 c;\n"
                                                       "void main() { c = vec4(besideTerm()); }\n");
    const std::string message =
        compileError({readGlsl(angled)}, {.systemIncludes = {dir_ / "system"}});
    EXPECT_EQ(message.rfind(angled.string() + ":2: ", 0), 0u) << message;
}

// The line of the included file, by the included file's path. glslang stops there, and then
// reads the including file on from the middle of the declaration it cut short: what it says
// about that is not passed on.
TEST_F(GlslTest, ErrorInAnIncludedFileNamesThatFile) {
    const fs::path common = write("shaders/common.glsl", "// helpers\n"
                                                         "\n"
                                                         "float broken() { return nowhere; }\n");
    const fs::path main = write("shaders/main.fs", "#version 330 core\n"
                                                   "#include \"common.glsl\"\n"
                                                   "out vec4 FragColor;\n"
                                                   "void main() {\n"
                                                   "    FragColor = vec4(1.0);\n"
                                                   "}\n");
    const std::string message = compileError({readGlsl(main)});
    ASSERT_EQ(linesOf(message).size(), 1u) << message;
    EXPECT_EQ(message.rfind(common.string() + ":3: 'nowhere' : undeclared identifier", 0), 0u)
        << message;
    expectOnlyMessages(message);
}

// The learner's lines after an #include keep their numbers.
TEST_F(GlslTest, LinesAfterAnIncludeKeepTheirNumbers) {
    write("shaders/common.glsl", "// helpers\n"
                                 "float twice(float x) { return 2.0 * x; }\n"
                                 "\n");
    const fs::path main = write("shaders/main.fs", "#version 330 core\n"
                                                   "#include \"common.glsl\"\n"
                                                   "out vec4 FragColor;\n"
                                                   "void main() {\n"
                                                   "    FragColor = vec4(twice(nowhere));\n"
                                                   "}\n");
    const std::string message = compileError({readGlsl(main)});
    EXPECT_EQ(message.rfind(main.string() + ":5: 'nowhere' : undeclared identifier", 0), 0u)
        << message;
}

// glslang 12 dies (a null dereference, fixed in glslang 14) when a loose uniform's name is
// declared before with another type; compileGlsl finds that first and says so, through macros
// and includes, at the learner's line.
TEST_F(GlslTest, RedeclaredUniformIsAnErrorNotACrash) {
    const auto expectRedeclared = [&](const std::string& declarations, const std::string& where) {
        const std::string text = "#version 330 core\n" + declarations +
                                 "out vec4 FragColor;\n"
                                 "void main() { FragColor = vec4(1.0); }\n";
        const std::string message = compileError({fragment(text, dir_ / "main.fs")});
        EXPECT_EQ(message.rfind(where, 0), 0u) << message;
        EXPECT_NE(message.find("redeclared with another type"), std::string::npos) << message;
        EXPECT_EQ(linesOf(message).size(), 1u) << message;
    };
    const std::string main = (dir_ / "main.fs").string();
    expectRedeclared("uniform vec3 lightPos;\nuniform float lightPos;\n", main + ":3: 'lightPos'");
    expectRedeclared("vec3 lightPos;\n\nuniform vec3 lightPos[2];\n", main + ":4: 'lightPos'");
    expectRedeclared("struct Light { vec3 p; };\nuniform float Light;\n", main + ":3: 'Light'");
    expectRedeclared("in VS_OUT { vec3 n; } fs_in;\nuniform float fs_in;\n", main + ":3: 'fs_in'");
    expectRedeclared("uniform Lights { vec3 lightPos; };\nuniform float lightPos;\n",
                     main + ":3: 'lightPos'");
    write("common.glsl", "// shared\n"
                         "#define DECLARE(type, name) uniform type name\n"
                         "uniform vec3 viewPos;\n");
    expectRedeclared("#include \"common.glsl\"\n/* a comment\nof two lines */\n"
                     "DECLARE(float, viewPos);\n",
                     main + ":5: 'viewPos' : redeclared with another type (declared at " +
                         (dir_ / "common.glsl").string() + ":3)");

    // What glslang itself takes or refuses stays so: the same type again, a function's name.
    for (const std::string declarations :
         {"uniform vec3 lightPos;\nuniform vec3 lightPos;\n",
          "float lightPos(float x) { return x; }\nuniform float lightPos;\n"}) {
        const std::vector<GlslSource> stages = {
            fragment("#version 330 core\n" + declarations +
                     "out vec4 FragColor;\nvoid main() { FragColor = vec4(1.0); }\n")};
        EXPECT_EQ(compileGlsl(stages).size(), 1u) << declarations;
    }
    const std::string message = compileError(
        {fragment("#version 330 core\nuniform vec3 lightPos;\nvec3 lightPos;\nout vec4 c;\n"
                  "void main() { c = vec4(1.0); }\n")});
    EXPECT_EQ(message.rfind("blinn.fs:3: 'lightPos' : redefinition", 0), 0u) << message;
}

TEST_F(GlslTest, MissingIncludeIsAnErrorNamingIt) {
    const fs::path main = write("shaders/main.fs", "#version 330 core\n"
                                                   "out vec4 FragColor;\n"
                                                   "#include \"missing.glsl\"\n"
                                                   "void main() { FragColor = vec4(1.0); }\n");
    const std::string message =
        compileError({readGlsl(main)}, {.systemIncludes = {dir_ / "system"}});
    EXPECT_EQ(message.rfind(main.string() + ":3: ", 0), 0u) << message;
    EXPECT_NE(message.find("missing.glsl"), std::string::npos) << message;
    // Where it looked: beside the file and the system folder.
    EXPECT_NE(message.find((dir_ / "shaders").string()), std::string::npos) << message;
    EXPECT_NE(message.find((dir_ / "system").string()), std::string::npos) << message;
    expectOnlyMessages(message);
}

TEST_F(GlslTest, IncludeCycleStops) {
    write("shaders/loop.glsl", "#include \"loop.glsl\"\n");
    const fs::path main = write("shaders/main.fs", "#version 330 core\n"
                                                   "#include \"loop.glsl\"\n"
                                                   "out vec4 c;\n"
                                                   "void main() { c = vec4(1.0); }\n");
    const std::string message = compileError({readGlsl(main)});
    EXPECT_NE(message.find("loop.glsl:1: "), std::string::npos) << message;
    EXPECT_NE(message.find("nested more than"), std::string::npos) << message;
}

TEST_F(GlslTest, StageOfExtensions) {
    EXPECT_EQ(stageOf("a.vert"), GlslStage::Vertex);
    EXPECT_EQ(stageOf("dir/a.vs"), GlslStage::Vertex);
    EXPECT_EQ(stageOf("a.frag"), GlslStage::Fragment);
    EXPECT_EQ(stageOf("a.fs"), GlslStage::Fragment);
    EXPECT_EQ(stageOf("a.comp"), GlslStage::Compute);
    for (const char* name : {"notes.txt", "shader.glsl", "frag"}) {
        try {
            stageOf(name);
            ADD_FAILURE() << name << ": no error";
        } catch (const Error& e) {
            EXPECT_EQ(e.code(), ExitCode::BadInput);
            EXPECT_EQ(std::string(e.what()).rfind(std::string(name) + ": ", 0), 0u) << e.what();
        }
    }
    EXPECT_EQ(toString(GlslStage::Vertex), "vertex");
    EXPECT_EQ(toString(GlslStage::Fragment), "fragment");
    EXPECT_EQ(toString(GlslStage::Compute), "compute");
}

TEST_F(GlslTest, ReadGlslNamesWhatIsWrong) {
    const fs::path file = write("a.frag", kFragment);
    const GlslSource source = readGlsl(file);
    EXPECT_EQ(source.stage, GlslStage::Fragment);
    EXPECT_EQ(source.path, file);
    EXPECT_EQ(source.text, kFragment);
    EXPECT_EQ(readGlsl(file, GlslStage::Vertex).stage, GlslStage::Vertex);
    const auto expectRefused = [](const fs::path& path, const std::string& reason) {
        try {
            readGlsl(path);
            ADD_FAILURE() << path << ": no error";
        } catch (const Error& e) {
            EXPECT_EQ(e.code(), ExitCode::BadInput);
            EXPECT_EQ(std::string(e.what()), path.string() + ": " + reason);
        }
    };
    expectRefused(dir_ / "none.frag", "no such GLSL file");
    fs::create_directories(dir_ / "folder.frag");
    expectRefused(dir_ / "folder.frag", "is a folder, not a GLSL file");
}

// Explicit layouts are kept as written; the auto-mapping only fills in what is missing.
TEST_F(GlslTest, Version450WithExplicitLayoutsCompiles) {
    const std::string vs = R"(#version 450
layout(location = 0) in vec3 position;
layout(location = 0) out vec3 worldPos;
layout(set = 0, binding = 0) uniform Frame { mat4 viewProjection; } frame;
void main() {
    worldPos = position;
    gl_Position = frame.viewProjection * vec4(position, 1.0);
}
)";
    const std::string fs = R"(#version 450
layout(location = 0) in vec3 worldPos;
layout(location = 0) out vec4 color;
layout(set = 0, binding = 0) uniform Frame { mat4 viewProjection; } frame;
layout(set = 1, binding = 2) uniform sampler2D albedo;
layout(push_constant) uniform Push { vec4 tint; } push;
void main() { color = texture(albedo, worldPos.xy) * push.tint; }
)";
    const std::vector<GlslModule> modules =
        compileGlsl(std::vector{vertex(vs, "a.vert"), fragment(fs, "a.frag")});
    const Interface v = reflect(modules[0].words, "a.vert");
    const Interface f = reflect(modules[1].words, "a.frag");
    EXPECT_EQ(v.bindings, (std::vector<Binding>{{0, 0, DescriptorType::UniformBuffer}}));
    EXPECT_EQ(f.bindings, (std::vector<Binding>{{0, 0, DescriptorType::UniformBuffer},
                                                {1, 2, DescriptorType::CombinedImageSampler}}));
    EXPECT_EQ(f.pushConstantSize, 16u);
    EXPECT_EQ(v.outputs, f.inputs);
}

TEST_F(GlslTest, ComputeStageCompiles) {
    const std::string cs = R"(#version 450
layout(local_size_x = 8, local_size_y = 8) in;
layout(binding = 0, rgba8) uniform writeonly image2D target;
void main() { imageStore(target, ivec2(gl_GlobalInvocationID.xy), vec4(1.0)); }
)";
    const std::vector<GlslModule> modules =
        compileGlsl(std::vector<GlslSource>{{GlslStage::Compute, "gamma.comp", cs}});
    ASSERT_EQ(modules.size(), 1u);
    const Interface c = reflect(modules[0].words, "gamma.comp");
    ASSERT_EQ(c.entryPoints.size(), 1u);
    EXPECT_EQ(c.entryPoints[0].stage, Stage::Compute);
    EXPECT_EQ(c.bindings, (std::vector<Binding>{{0, 0, DescriptorType::StorageImage}}));
}

// glslang is initialized once and compiles on several threads at a time; each thread's modules
// equal the ones compiled alone.
TEST_F(GlslTest, CompilesOnSeveralThreadsAtOnce) {
    const std::vector<GlslSource> stages = {vertex(kVertex), fragment(kFragment)};
    const std::vector<GlslModule> alone = compileGlsl(stages);
    std::vector<int> matches(3, 0);
    std::vector<std::thread> threads;
    for (std::size_t t = 0; t < matches.size(); ++t)
        threads.emplace_back([&, t] {
            for (int i = 0; i < 10; ++i) {
                const std::vector<GlslModule> modules = compileGlsl(stages);
                if (modules.size() == 2 && modules[0].words == alone[0].words &&
                    modules[1].words == alone[1].words)
                    ++matches[t];
            }
        });
    for (std::thread& thread : threads)
        thread.join();
    for (int count : matches)
        EXPECT_EQ(count, 10);
}

} // namespace
