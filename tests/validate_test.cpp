// `halfway validate`: the project's modules pass, bad inputs get one-line messages and exit 2,
// fixtures that drift from render/pipeline_interface.h are caught, --variants covers its claims.
#include <algorithm>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "run_halfway.h"

namespace {

namespace fs = std::filesystem;
using halfway::test::Outcome;
using halfway::test::runHalfway;

// A halfway module given as a file is compared with halfway's interface only when asked.
const std::string kCompared = "validate --interface halfway ";

std::string slurp(const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

class ValidateTest : public halfway::test::ScratchTest {
  protected:
    static std::string module(const std::string& name) {
        return slurp(fs::path(HALFWAY_SPIRV_DIR) / (name + ".spv"));
    }
    // halfway's shader `name` with `from` replaced by `to`, compiled to DIR/out/NAME.spv.
    fs::path compileEdited(const std::string& name, const std::string& from,
                           const std::string& to) {
        std::string source = slurp(fs::path(HALFWAY_SHADER_DIR) / name);
        std::size_t at = source.find(from);
        EXPECT_NE(at, std::string::npos) << name << " lacks \"" << from << "\"";
        if (at != std::string::npos) source.replace(at, from.size(), to);
        fs::path edited = write(name, source);
        fs::create_directories(dir_ / "out");
        fs::path out = dir_ / "out" / (name + ".spv");
        std::string command = std::string(HALFWAY_GLSLANG) + " --target-env vulkan1.3 --quiet -I" +
                              HALFWAY_SHADER_DIR + " -o " + out.string() + " " + edited.string();
        EXPECT_EQ(std::system(command.c_str()), 0) << command;
        return out;
    }
    // GLSL `source` compiled to `out` (its folders made); `name` ("x.frag") gives the stage.
    void compileGlsl(const std::string& name, const std::string& source, const fs::path& out) {
        fs::create_directories(dir_ / "glsl");
        fs::create_directories(out.parent_path());
        fs::path glsl = write("glsl/" + name, source);
        std::string command = std::string(HALFWAY_GLSLANG) + " --target-env vulkan1.3 --quiet -o " +
                              out.string() + " " + glsl.string();
        EXPECT_EQ(std::system(command.c_str()), 0) << command;
    }
    // A failure's message: one line on stderr, "halfway: FILE: ...", containing every word.
    static void expectMessage(const Outcome& run, const fs::path& file,
                              std::initializer_list<std::string> words) {
        EXPECT_EQ(run.code, 2) << run.err;
        EXPECT_EQ(run.err.rfind("halfway: " + file.string() + ": ", 0), 0u) << run.err;
        EXPECT_EQ(std::count(run.err.begin(), run.err.end(), '\n'), 1)
            << "not one line: " << run.err;
        for (const auto& word : words)
            EXPECT_NE(run.err.find(word), std::string::npos)
                << "message lacks \"" << word << "\": " << run.err;
    }
};

TEST_F(ValidateTest, ProjectModulesPass) {
    Outcome run = runHalfway("validate");
    ASSERT_EQ(run.code, 0) << run.out << run.err;
    EXPECT_EQ(run.err, "");
    for (const char* name : {"forward.vert", "forward.frag", "decode_table.comp"})
        EXPECT_NE(run.out.find(std::string(name) + ".spv: OK"), std::string::npos) << run.out;
    EXPECT_NE(run.out.find("interface matches halfway's forward.frag"), std::string::npos);
    EXPECT_NE(run.out.find(" 0 failed"), std::string::npos) << run.out;
}

TEST_F(ValidateTest, JsonReportsEveryModule) {
    Outcome run = runHalfway("validate --json");
    ASSERT_EQ(run.code, 0) << run.err;
    auto report = nlohmann::json::parse(run.out);
    EXPECT_TRUE(report["ok"].get<bool>());
    EXPECT_GE(report["modules"].size(), 3u);
    std::set<std::string> slots;
    for (const auto& m : report["modules"]) {
        EXPECT_TRUE(m["ok"].get<bool>()) << m.dump();
        if (!m["slot"].is_null()) slots.insert(m["slot"].get<std::string>());
    }
    for (const char* name : {"forward.vert", "forward.frag", "decode_table.comp", "gamma.comp"})
        EXPECT_TRUE(slots.count(name)) << name << " was not checked against its slot";
}

TEST_F(ValidateTest, TruncatedModule) {
    std::string words = module("forward.frag");
    auto cut = write("forward.frag.spv", words.substr(0, words.size() / 2 / 4 * 4));
    expectMessage(runHalfway("validate " + cut.string()), cut, {"invalid SPIR-V", "instruction"});
    auto odd = write("odd.spv", words.substr(0, 1001));
    expectMessage(runHalfway("validate " + odd.string()), odd, {"whole number of 32-bit words"});
}

TEST_F(ValidateTest, WrongMagicNumber) {
    std::string words = module("forward.frag");
    words[0] = '\x42';
    auto file = write("forward.frag.spv", words);
    expectMessage(runHalfway("validate " + file.string()), file, {"wrong magic number"});
}

TEST_F(ValidateTest, ModuleOfAnotherStage) {
    auto file = write("forward.frag.spv", module("forward.vert"));
    expectMessage(runHalfway(kCompared + file.string()), file,
                  {"vertex shader", "forward.frag must be a fragment shader"});
}

// A GLSL file is compiled (docs/your-shader.md; its includes are found beside halfway.glsl
// too) and checked against the names halfway feeds: halfway's own forward.frag is not fed by
// name, and every problem is a line at its declaration.
TEST_F(ValidateTest, GlslSourceIsCompiledAndChecked) {
    auto file = write("forward.frag", slurp(fs::path(HALFWAY_SHADER_DIR) / "forward.frag"));
    Outcome run = runHalfway("validate " + file.string());
    EXPECT_EQ(run.code, 2);
    EXPECT_EQ(run.err.rfind("halfway: " + file.string() + ":", 0), 0u) << run.err;
    EXPECT_NE(run.err.find(file.string() + ":13: uniform `frame` is not a name halfway feeds"),
              std::string::npos)
        << run.err;
    EXPECT_NE(run.err.find(file.string() + ":20: input `inPlane` is not a name halfway feeds"),
              std::string::npos)
        << run.err;
}

TEST_F(ValidateTest, EmptyFileAndFolder) {
    auto file = write("empty.spv", "");
    expectMessage(runHalfway("validate " + file.string()), file, {"empty file"});
    fs::create_directories(dir_ / "nothing");
    expectMessage(runHalfway("validate " + (dir_ / "nothing").string()), dir_ / "nothing",
                  {"no .spv modules"});
}

TEST_F(ValidateTest, MissingFile) {
    auto file = dir_ / "absent.spv";
    expectMessage(runHalfway("validate " + file.string()), file, {"no such"});
}

TEST_F(ValidateTest, UnknownNameIsValidatedAlone) {
    auto file = write("mine.spv", module("forward.frag"));
    Outcome run = runHalfway("validate " + file.string());
    EXPECT_EQ(run.code, 0) << run.err;
    EXPECT_NE(run.out.find("not checked: no module slot named mine"), std::string::npos) << run.out;
}

TEST_F(ValidateTest, WrongBindingIsCaught) {
    auto file = compileEdited("forward.frag", "binding = HW_BINDING_TEXTURE", "binding = 5");
    expectMessage(runHalfway(kCompared + file.string()), file,
                  {"interface differs", "set 1 binding 0 is missing",
                   "set 1 binding 5 (combined image sampler) is not in halfway's layout"});
}

TEST_F(ValidateTest, WrongDescriptorTypeIsCaught) {
    auto file =
        compileEdited("forward.vert", "std140) uniform Frame", "std430) readonly buffer Frame");
    expectMessage(runHalfway(kCompared + file.string()), file,
                  {"set 0 binding 0 is storage buffer, expected uniform buffer"});
}

// forward.frag's constants spelled out, as HW_FORWARD_CONSTANTS declares them, for edits of one.
const std::string kForwardConstants = R"(layout(constant_id = 0) const int specularModel = 1;
layout(constant_id = 1) const int lightCount = 1;
layout(constant_id = 2) const int attenuation = 2;
layout(constant_id = 3) const int encode = 0;
layout(constant_id = 4) const int transfer = 0;
layout(constant_id = 5) const int textureMode = 0;
layout(constant_id = 6) const bool writeLinear = false;
layout(constant_id = 7) const int exponent = 0;
layout(constant_id = 8) const bool specularAlbedo = false;
layout(constant_id = 9) const float minDistance2 = 1e-4;
layout(constant_id = 10) const float invMinDistance = 100.0;
layout(constant_id = 11) const float gammaValue = 2.2;
layout(constant_id = 12) const bool greyLights = false;
layout(constant_id = 13) const int view = 0;
layout(constant_id = 14) const bool normalMap = false;
layout(constant_id = 15) const bool specularMap = false;
)";
const std::string kForwardDeclaration = "HW_FORWARD_CONSTANTS(HW_DECLARE_SPEC_CONSTANT)";

std::string replaced(std::string text, const std::string& from, const std::string& to) {
    text.replace(text.find(from), from.size(), to);
    return text;
}

TEST_F(ValidateTest, MissingSpecConstantIsCaught) {
    auto file = compileEdited(
        "forward.frag", kForwardDeclaration,
        replaced(kForwardConstants, "layout(constant_id = 6) const bool", "const bool"));
    expectMessage(runHalfway(kCompared + file.string()), file,
                  {"specialization constant 6 is missing (expected bool default 0)"});
}

TEST_F(ValidateTest, WrongSpecDefaultIsCaught) {
    auto file = compileEdited(
        "forward.frag", kForwardDeclaration,
        replaced(kForwardConstants, "const int attenuation = 2;", "const int attenuation = 1;"));
    expectMessage(runHalfway(kCompared + file.string()), file,
                  {"specialization constant 2 is int default 1, expected int default 2"});
}

TEST_F(ValidateTest, WrongPushConstantSizeIsCaught) {
    auto file =
        compileEdited("gamma.comp", "float gammaValue;", "float gammaValue;\n    float extra;");
    expectMessage(runHalfway(kCompared + file.string()), file,
                  {"push-constant block is 16 bytes, expected 12"});
}

TEST_F(ValidateTest, WrongOutputIsCaught) {
    auto file = compileEdited("forward.vert", "flat out vec4 outAlbedo;",
                              "flat out vec4 outAlbedo; layout(location = 30) out uint outStray;");
    expectMessage(runHalfway(kCompared + file.string()), file,
                  {"output location 30 (uint) is not in halfway's layout"});
}

// A module named like halfway's is compared with it when asked, and only then.
TEST_F(ValidateTest, HalfwayModuleByFileIsComparedWhenAsked) {
    auto file = compileEdited("forward.frag", "binding = HW_BINDING_TEXTURE", "binding = 5");
    Outcome plain = runHalfway("validate " + file.string());
    EXPECT_EQ(plain.code, 0) << plain.err;
    EXPECT_NE(plain.out.find("interface not compared with halfway's forward.frag without "
                             "--interface halfway)"),
              std::string::npos)
        << plain.out;
    Outcome none = runHalfway("validate --interface none " + file.string());
    EXPECT_EQ(none.code, 0) << none.err;
    // halfway's own modules are compared by default, and not with --interface none.
    Outcome builtin = runHalfway("validate --interface none --json");
    ASSERT_EQ(builtin.code, 0) << builtin.err;
    const auto builtinReport = nlohmann::json::parse(builtin.out);
    EXPECT_GE(builtinReport["modules"].size(), 5u);
    for (const auto& m : builtinReport["modules"])
        EXPECT_TRUE(m["slot"].is_null()) << m.dump();
    Outcome bad = runHalfway("validate --interface theirs " + file.string());
    EXPECT_EQ(bad.code, 2);
    EXPECT_NE(bad.err.find("--interface"), std::string::npos) << bad.err;
}

// Modules of another project, compiled here from GLSL written for the test.
const char* const kForeignShaders[][2] = {
    {"other.vert", R"(#version 450
layout(push_constant) uniform Push { mat4 transform; vec4 tint; } push;
layout(constant_id = 3) const int kCopies = 2;
layout(location = 0) in vec3 position;
layout(location = 0) out vec4 colour;
void main() {
    gl_Position = push.transform * vec4(position, 1.0) + vec4(float(kCopies));
    colour = push.tint;
})"},
    {"other.frag", R"(#version 450
layout(constant_id = 7) const float kScale = 0.5;
layout(constant_id = 8) const bool kInvert = false;
layout(set = 0, binding = 1) uniform sampler2D image;
layout(set = 1, binding = 0) uniform Params { vec4 bias; } params;
layout(location = 0) in vec4 colour;
layout(location = 0) out vec4 result;
void main() {
    vec4 c = texture(image, colour.xy) * kScale + params.bias;
    result = kInvert ? 1.0 - c : c;
})"},
    {"other.comp", R"(#version 450
layout(local_size_x_id = 0) in;
layout(constant_id = 1) const uint kStride = 4;
layout(set = 0, binding = 0, std430) buffer Data { uint values[]; } data;
layout(push_constant) uniform Push { uint count; } push;
void main() {
    uint i = gl_GlobalInvocationID.x * kStride;
    if (i < push.count) data.values[i] += 1u;
})"},
    {"other.geom", R"(#version 450
layout(triangles) in;
layout(triangle_strip, max_vertices = 3) out;
layout(location = 0) in vec4 inColour[];
layout(location = 0) out vec4 outColour;
void main() {
    for (int i = 0; i < 3; ++i) {
        gl_Position = gl_in[i].gl_Position;
        outColour = inColour[i];
        EmitVertex();
    }
    EndPrimitive();
})"},
};

std::vector<std::uint32_t> words(const std::string& bytes) {
    std::vector<std::uint32_t> out(bytes.size() / 4);
    std::memcpy(out.data(), bytes.data(), out.size() * 4);
    return out;
}
std::string bytes(const std::vector<std::uint32_t>& words) {
    return std::string(reinterpret_cast<const char*>(words.data()), words.size() * 4);
}

class ForeignModulesTest : public ValidateTest {
  protected:
    // DIR/mods: the four shaders compiled, plus two copies of other.comp that the linked
    // SPIRV-Tools cannot check: one declaring capability 4473, one an unknown extension.
    fs::path compileForeign() {
        fs::path mods = dir_ / "mods";
        fs::create_directories(mods);
        for (const auto& [name, source] : kForeignShaders) {
            fs::path glsl = write(name, source);
            std::string command =
                std::string(HALFWAY_GLSLANG) + " --target-env vulkan1.3 --quiet -o " +
                (mods / (std::string(name) + ".spv")).string() + " " + glsl.string();
            EXPECT_EQ(std::system(command.c_str()), 0) << command;
        }
        std::vector<std::uint32_t> comp = words(slurp(mods / "other.comp.spv"));
        EXPECT_GT(comp.size(), 5u);
        std::vector<std::uint32_t> capability = comp;
        capability.insert(capability.begin() + 5, {(2u << 16) | 17u, 4473u}); // OpCapability 4473
        std::ofstream(mods / "future_capability.comp.spv", std::ios::binary) << bytes(capability);
        // OpExtension (opcode 10) after the last OpCapability (17).
        std::size_t at = 5;
        while (at < comp.size() && (comp[at] & 0xffffu) == 17u)
            at += comp[at] >> 16;
        const std::string name = "SPV_HALFWAY_from_the_future";
        std::vector<std::uint32_t> text(name.size() / 4 + 1, 0);
        std::memcpy(text.data(), name.data(), name.size());
        std::vector<std::uint32_t> extension = comp;
        extension.insert(extension.begin() + std::ptrdiff_t(at), text.begin(), text.end());
        extension.insert(extension.begin() + std::ptrdiff_t(at),
                         (std::uint32_t(1 + text.size()) << 16) | 10u);
        std::ofstream(mods / "future_extension.comp.spv", std::ios::binary) << bytes(extension);
        return mods;
    }
};

TEST_F(ForeignModulesTest, JsonDescribesEachModuleAndWhatCouldNotBeChecked) {
    fs::path mods = compileForeign();
    Outcome run = runHalfway("validate --json " + mods.string());
    EXPECT_EQ(run.code, 5) << "not checked, nothing invalid: exit 5\n" << run.out << run.err;
    auto report = nlohmann::json::parse(run.out);
    EXPECT_FALSE(report["ok"].get<bool>());
    EXPECT_EQ(report["exit_code"], 5);
    const std::string version = report["spirv_tools"].get<std::string>();
    EXPECT_EQ(version.rfind("v", 0), 0u) << version;
    std::map<std::string, nlohmann::json> byName;
    for (const auto& m : report["modules"])
        byName[fs::path(m["path"].get<std::string>()).filename().string()] = m;
    ASSERT_EQ(byName.size(), 6u) << run.out;
    using nlohmann::json;
    const json vert = byName["other.vert.spv"], frag = byName["other.frag.spv"],
               comp = byName["other.comp.spv"], geom = byName["other.geom.spv"];
    for (const json& m : {vert, frag, comp, geom}) {
        EXPECT_EQ(m["status"], "ok") << m.dump();
        EXPECT_TRUE(m["ok"].get<bool>()) << m.dump();
        EXPECT_EQ(m["entry_points"].size(), 1u) << m.dump();
        EXPECT_EQ(m["entry_points"][0]["name"], "main");
    }
    EXPECT_EQ(vert["stages"], json({"vertex"}));
    EXPECT_EQ(frag["stages"], json({"fragment"}));
    EXPECT_EQ(comp["stages"], json({"compute"}));
    EXPECT_EQ(geom["stages"], json({"geometry"}));
    EXPECT_EQ(vert["push_constant_bytes"], 80);
    EXPECT_EQ(vert["bindings"], json::array());
    EXPECT_EQ(vert["spec_constants"], json::parse(R"([{"id":3,"type":"int","default":2}])"));
    EXPECT_EQ(frag["push_constant_bytes"], 0);
    EXPECT_EQ(frag["bindings"],
              json::parse(R"([{"set":0,"binding":1,"type":"combined image sampler"},
                                               {"set":1,"binding":0,"type":"uniform buffer"}])"));
    EXPECT_EQ(frag["spec_constants"], json::parse(R"([{"id":7,"type":"float","default":0.5},
                                                     {"id":8,"type":"bool","default":false}])"));
    EXPECT_EQ(comp["push_constant_bytes"], 4);
    EXPECT_EQ(comp["bindings"], json::parse(R"([{"set":0,"binding":0,"type":"storage buffer"}])"));
    EXPECT_EQ(comp["spec_constants"], json::parse(R"([{"id":0,"type":"uint","default":1},
                                                     {"id":1,"type":"uint","default":4}])"));
    EXPECT_EQ(geom["spec_constants"], json::array());

    for (const char* name : {"future_capability.comp.spv", "future_extension.comp.spv"}) {
        const json& m = byName[name];
        EXPECT_EQ(m["status"], "not checked") << m.dump();
        EXPECT_FALSE(m["ok"].get<bool>());
        EXPECT_EQ(m["problems"], json::array()) << "reported as invalid: " << m.dump();
        // What SPIRV-Tools knows of it is still read.
        EXPECT_EQ(m["bindings"], comp["bindings"]) << m.dump();
        EXPECT_EQ(m["spec_constants"], comp["spec_constants"]);
    }
    EXPECT_EQ(byName["future_capability.comp.spv"]["unknown"], json({"capability 4473"}));
    EXPECT_EQ(byName["future_extension.comp.spv"]["unknown"],
              json({"extension SPV_HALFWAY_from_the_future"}));
}

// The line output, stdout and stderr in one file as a CI log has them: every line whole, the
// unknown capability named with the SPIRV-Tools version, each module's interface listed.
TEST_F(ForeignModulesTest, LinesNameTheUnknownAndNeverInterleave) {
    fs::path mods = compileForeign();
    fs::path log = dir_ / "log.txt";
    std::string command =
        std::string(HALFWAY_BINARY) + " validate " + mods.string() + " >" + log.string() + " 2>&1";
    int status = std::system(command.c_str());
    ASSERT_TRUE(WIFEXITED(status));
    EXPECT_EQ(WEXITSTATUS(status), 5);
    std::istringstream lines(slurp(log));
    std::vector<std::string> all;
    for (std::string line; std::getline(lines, line);)
        all.push_back(line);
    ASSERT_EQ(all.size(), 6u * 2 + 1) << slurp(log);
    for (std::size_t i = 0; i + 1 < all.size(); i += 2) {
        const std::string& status = all[i];
        EXPECT_TRUE(status.rfind(mods.string() + "/", 0) == 0 ||
                    status.rfind("halfway: " + mods.string() + "/", 0) == 0)
            << "line " << i << ": " << status;
        EXPECT_EQ(all[i + 1].rfind("  entry points: main (", 0), 0u) << all[i + 1];
    }
    const std::string future = "halfway: " + (mods / "future_capability.comp.spv").string() +
                               ": capability 4473 is unknown to SPIRV-Tools v";
    EXPECT_TRUE(std::any_of(all.begin(), all.end(), [&](const std::string& line) {
        return line.rfind(future, 0) == 0 && line.ends_with(": not checked");
    })) << slurp(log);
    const std::string text = slurp(log);
    EXPECT_NE(text.find("other.comp.spv: OK"), std::string::npos);
    EXPECT_NE(text.find("entry points: main (geometry)"), std::string::npos);
    EXPECT_NE(text.find("descriptor bindings: set 0 binding 1 combined image sampler, set 1 "
                        "binding 0 uniform buffer; push constants: none; specialization "
                        "constants: 7 float = 0.5, 8 bool = false"),
              std::string::npos)
        << text;
    EXPECT_NE(text.find("push constants: 80 bytes; specialization constants: 3 int = 2"),
              std::string::npos)
        << text;
    EXPECT_EQ(all.back().rfind("validate: 6 modules, 4 OK, 2 not checked (SPIRV-Tools v", 0), 0u)
        << all.back();
    EXPECT_TRUE(all.back().ends_with("), 0 failed")) << all.back();
}

// Not checked and invalid together: the invalid module decides, exit 2.
TEST_F(ForeignModulesTest, InvalidBeatsNotChecked) {
    fs::path mods = compileForeign();
    std::string comp = slurp(mods / "other.comp.spv");
    std::ofstream(mods / "truncated.comp.spv", std::ios::binary)
        << comp.substr(0, comp.size() / 2 / 4 * 4);
    Outcome run = runHalfway("validate --json " + mods.string());
    EXPECT_EQ(run.code, 2) << run.out << run.err;
    auto report = nlohmann::json::parse(run.out);
    EXPECT_EQ(report["exit_code"], 2);
    for (const auto& m : report["modules"])
        if (m["path"].get<std::string>().ends_with("truncated.comp.spv")) {
            EXPECT_EQ(m["status"], "invalid") << m.dump();
        }
}

// Another project's uber shaders: other bindings, inputs and push constants than halfway's.
const char* const kTheirUberFrag = R"(#version 450
layout(set = 0, binding = 0) uniform sampler2D colourMap;
layout(set = 0, binding = 1) uniform UBO { vec4 tint; } ubo;
layout(location = 0) in vec2 inUV;
layout(location = 0) out vec4 outFragColor;
void main() { outFragColor = texture(colourMap, inUV) * ubo.tint; })";
const char* const kTheirUberVert = R"(#version 450
layout(set = 0, binding = 0) uniform UBO { mat4 projection; mat4 view; } ubo;
layout(push_constant) uniform PushConsts { mat4 model; } push;
layout(location = 0) in vec3 inPos;
layout(location = 1) in vec2 inUV;
layout(location = 0) out vec2 outUV;
void main() {
    outUV = inUV;
    gl_Position = ubo.projection * ubo.view * push.model * vec4(inPos, 1.0);
})";

// A module named like one of halfway's is another project's: valid, its interface its own.
TEST_F(ValidateTest, ForeignModuleNamedLikeHalfwaysIsNotJudgedByHalfwaysInterface) {
    const fs::path frag = dir_ / "theirs" / "uber.frag.spv";
    compileGlsl("uber.frag", kTheirUberFrag, frag);
    Outcome run = runHalfway("validate " + frag.string());
    EXPECT_EQ(run.code, 0) << run.err;
    EXPECT_EQ(run.err, "");
    EXPECT_EQ(run.out.rfind(frag.string() + ": OK (valid for Vulkan 1.3; interface not compared "
                                            "with halfway's uber.frag",
                            0),
              0u)
        << run.out;
    // Asked for, the comparison finds what halfway's uber.frag has and theirs need not.
    expectMessage(runHalfway(kCompared + frag.string()), frag,
                  {"interface differs from halfway's uber.frag", "push-constant block is 0 bytes"});
}

// A tree laid out like SaschaWillems/Vulkan's shaders/glsl/: modules only in subfolders, named
// like halfway's or not, one that SPIRV-Tools cannot check, sources beside them.
TEST_F(ForeignModulesTest, FoldersAreSearchedInFullInPathOrder) {
    const fs::path mods = compileForeign();
    const fs::path tree = dir_ / "shaders" / "glsl";
    compileGlsl("uber.frag", kTheirUberFrag, tree / "texture" / "uber.frag.spv");
    compileGlsl("uber.vert", kTheirUberVert, tree / "texture" / "uber.vert.spv");
    std::ofstream(tree / "texture" / "uber.frag") << kTheirUberFrag; // not a module
    fs::create_directories(tree / "compute" / "deeper");
    fs::copy_file(mods / "other.comp.spv", tree / "compute" / "deeper" / "other.comp.spv");
    fs::copy_file(mods / "future_capability.comp.spv",
                  tree / "compute" / "future_capability.comp.spv");
    // A folder named like a module is searched, not read.
    fs::create_directories(tree / "odd.spv");
    fs::copy_file(mods / "other.frag.spv", tree / "odd.spv" / "inside.frag.spv");
    const std::vector<fs::path> expected = {
        tree / "compute" / "deeper" / "other.comp.spv",
        tree / "compute" / "future_capability.comp.spv", tree / "odd.spv" / "inside.frag.spv",
        tree / "texture" / "uber.frag.spv", tree / "texture" / "uber.vert.spv"};

    Outcome run = runHalfway("validate " + tree.string());
    EXPECT_EQ(run.code, 5) << "4 OK, 1 not checked: exit 5\n" << run.out << run.err;
    std::vector<fs::path> order;
    std::istringstream lines(run.out + run.err);
    for (std::string line; std::getline(lines, line);)
        for (const fs::path& file : expected)
            if (line.rfind(file.string() + ": OK", 0) == 0) order.push_back(file);
    EXPECT_EQ(run.err.rfind("halfway: " + expected[1].string() + ": capability 4473", 0), 0u)
        << run.err;
    const std::vector<fs::path> ok = {expected[0], expected[2], expected[3], expected[4]};
    EXPECT_EQ(order, ok) << run.out;
    EXPECT_NE(run.out.find("validate: 5 modules, 4 OK, 1 not checked (SPIRV-Tools v"),
              std::string::npos)
        << run.out;
    EXPECT_NE(run.out.find("), 0 failed"), std::string::npos) << run.out;

    Outcome json = runHalfway("validate --json " + (dir_ / "shaders").string());
    EXPECT_EQ(json.code, 5) << json.err;
    std::vector<fs::path> paths;
    const auto jsonReport = nlohmann::json::parse(json.out);
    for (const auto& m : jsonReport["modules"])
        paths.push_back(m["path"].get<std::string>());
    EXPECT_TRUE(std::is_sorted(expected.begin(), expected.end()));
    EXPECT_EQ(paths, expected);

    // Compared with halfway's interface, their two uber modules differ from halfway's.
    Outcome compared = runHalfway(kCompared + "--json " + tree.string());
    EXPECT_EQ(compared.code, 2) << compared.err;
    std::set<std::string> invalid;
    const auto comparedReport = nlohmann::json::parse(compared.out);
    for (const auto& m : comparedReport["modules"])
        if (m["status"] == "invalid") invalid.insert(m["path"].get<std::string>());
    EXPECT_EQ(invalid, (std::set<std::string>{expected[3].string(), expected[4].string()}));

    // Subfolders without modules are still an empty folder.
    fs::create_directories(dir_ / "hollow" / "sub" / "subsub");
    expectMessage(runHalfway("validate " + (dir_ / "hollow").string()), dir_ / "hollow",
                  {"folder holds no .spv modules"});
}

// --variants --pairwise: every pair of values of two constants occurs in a variant that passes,
// and the covered values are the full sweep's (the quick tier of the variants check).
TEST_F(ValidateTest, VariantsPairwiseCoverEveryPair) {
    Outcome run = runHalfway("validate --variants --pairwise --json");
    ASSERT_EQ(run.code, 0) << run.err << run.out.substr(0, 2000);
    auto report = nlohmann::json::parse(run.out);
    const auto& covered = report["covered"];
    ASSERT_TRUE(covered.contains("forward.frag"));
    EXPECT_EQ(covered["forward.frag"]["light count"], nlohmann::json({0, 1, 2, 4, 16, 64}));
    std::size_t full = 1, pairwise = 0;
    for (const auto& [name, values] : covered["forward.frag"].items())
        full *= values.size();
    for (const auto& [module, choices] : covered.items()) {
        std::vector<nlohmann::json> runs;
        for (const auto& v : report["variants"])
            if (v["module"] == module) {
                EXPECT_TRUE(v["ok"].get<bool>()) << v.dump();
                runs.push_back(v["constants"]);
            }
        if (module == "forward.frag") pairwise = runs.size();
        std::vector<std::string> names;
        for (const auto& [name, values] : choices.items())
            names.push_back(name);
        for (std::size_t a = 0; a < names.size(); ++a)
            for (std::size_t b = a + 1; b < names.size(); ++b)
                for (const auto& x : choices[names[a]])
                    for (const auto& y : choices[names[b]])
                        EXPECT_TRUE(std::any_of(
                            runs.begin(), runs.end(),
                            [&](const auto& c) { return c[names[a]] == x && c[names[b]] == y; }))
                            << module << ": no variant with " << names[a] << "=" << x << " and "
                            << names[b] << "=" << y;
    }
    EXPECT_LT(pairwise * 20, full) << "the pairwise set is hardly smaller than the full sweep";
}

// A fragment variant that fails only when it runs: attenuation 1 (inverse) discards every
// fragment, attenuation 0 (none) writes NaN radiance. Both validate, specialize and match the
// interface, so only drawing them shows it: the probe must cover a pixel (over a zero-area strip
// no fragment shader runs, and this module would pass) and read it back.
TEST_F(ValidateTest, VariantsRunTheFragmentShader) {
    auto file = compileEdited("forward.frag", "    if (writeLinear)\n",
                              "    if (attenuation == kAttenuationInverse) discard;\n"
                              "    if (attenuation == kAttenuationNone)\n"
                              "        radiance = vec3(uintBitsToFloat(0x7fc00000u));\n"
                              "    if (writeLinear)\n");
    Outcome run =
        runHalfway("validate --variants --pairwise --json --interface halfway " + file.string());
    EXPECT_EQ(run.code, 2) << run.err;
    auto report = nlohmann::json::parse(run.out);
    int discarded = 0, nan = 0, passed = 0;
    for (const auto& v : report["variants"]) {
        const int attenuation = v["constants"]["attenuation"];
        const bool linear = v["constants"]["write linear"] != 0;
        const std::string problems = v["problems"].dump();
        if (attenuation == 1) { // every one, those that specialize to one module included
            EXPECT_FALSE(v["ok"].get<bool>()) << v.dump();
            EXPECT_NE(problems.find("the fragment shader wrote no pixel"), std::string::npos)
                << v.dump();
            ++discarded;
        } else if (attenuation == 0 && linear) {
            EXPECT_FALSE(v["ok"].get<bool>()) << v.dump();
            EXPECT_NE(problems.find("non-finite radiance"), std::string::npos) << v.dump();
            ++nan;
        } else {
            EXPECT_TRUE(v["ok"].get<bool>()) << v.dump();
            ++passed;
        }
    }
    EXPECT_GT(discarded, 0);
    EXPECT_GT(nan, 0);
    EXPECT_GT(passed, 0);
}

// --optimize renders with modules in a temporary folder through HALFWAY_SPIRV_DIR: a run that
// fails (here: no seed scenes) leaves no folder behind.
TEST_F(ValidateTest, FailedOptimizeLeavesNoTemporaryFolder) {
    const fs::path tmp = dir_ / "tmp";
    fs::create_directories(tmp);
    Outcome run = runHalfway("validate --optimize --scenes " + (dir_ / "none").string(),
                             "TMPDIR=" + tmp.string());
    EXPECT_EQ(run.code, 2) << run.out << run.err;
    EXPECT_NE(run.err.find("none"), std::string::npos) << run.err;
    for (const auto& entry : fs::directory_iterator(tmp))
        ADD_FAILURE() << "left behind: " << entry.path();
}

// The combinations of the covered values of `names` that no run (constants by name) has.
std::vector<std::string> missingCombinations(const std::vector<nlohmann::json>& runs,
                                             const nlohmann::json& choices,
                                             const std::vector<std::string>& names) {
    std::set<std::string> seen;
    for (const auto& c : runs) {
        nlohmann::json tuple = nlohmann::json::array();
        for (const auto& name : names)
            tuple.push_back(c[name]);
        seen.insert(tuple.dump());
    }
    std::vector<std::string> out;
    std::vector<std::size_t> index(names.size(), 0);
    for (bool more = !names.empty(); more;) {
        nlohmann::json tuple = nlohmann::json::array();
        for (std::size_t i = 0; i < names.size(); ++i)
            tuple.push_back(choices[names[i]][index[i]]);
        if (!seen.count(tuple.dump())) out.push_back(tuple.dump());
        more = false;
        for (std::size_t i = names.size(); i-- > 0;) {
            if (++index[i] < choices[names[i]].size()) {
                more = true;
                break;
            }
            index[i] = 0;
        }
    }
    return out;
}

// Each module's variants in a report: every one passed, ran once, within the claimed values.
std::map<std::string, std::vector<nlohmann::json>> checkedRuns(const nlohmann::json& report) {
    std::map<std::string, std::vector<nlohmann::json>> runs;
    const auto& covered = report["covered"];
    for (const auto& v : report["variants"]) {
        const std::string module = v["module"];
        EXPECT_TRUE(v["ok"].get<bool>()) << v.dump();
        for (const auto& [name, value] : v["constants"].items()) {
            const auto& claimed = covered[module][name];
            EXPECT_NE(std::find(claimed.begin(), claimed.end(), value), claimed.end())
                << module << " " << name << "=" << value << " not in " << claimed;
        }
        for (const auto& earlier : runs[module])
            EXPECT_NE(earlier, v["constants"]) << "run twice: " << v["constants"];
        runs[module].push_back(v["constants"]);
    }
    return runs;
}

// Plain --variants runs every combination of the covered values once; here of the two small
// modules' (gamma.comp's 30, uber.frag's 2), given as files and compared with halfway's.
TEST_F(ValidateTest, VariantsRunEveryCombination) {
    const fs::path spirv = HALFWAY_SPIRV_DIR;
    Outcome run =
        runHalfway(kCompared + "--variants --json " + (spirv / "gamma.comp.spv").string() + " " +
                   (spirv / "uber.frag.spv").string());
    ASSERT_EQ(run.code, 0) << run.err << run.out.substr(0, 2000);
    auto report = nlohmann::json::parse(run.out);
    EXPECT_TRUE(report["strength"].is_null());
    const auto& covered = report["covered"];
    EXPECT_EQ(covered.size(), 2u) << covered;
    EXPECT_EQ(covered["gamma.comp"]["transfer"], nlohmann::json({0, 1, 2, 3, 4}));
    EXPECT_EQ(covered["gamma.comp"]["intermediate read"].size(), 3u);
    auto runs = checkedRuns(report);
    for (const auto& [module, choices] : covered.items()) {
        std::vector<std::string> names;
        std::size_t product = 1;
        for (const auto& [name, values] : choices.items())
            names.push_back(name), product *= values.size();
        EXPECT_EQ(runs[module].size(), product) << module;
        for (const auto& gap : missingCombinations(runs[module], choices, names))
            ADD_FAILURE() << module << ": no variant " << gap;
    }
    EXPECT_EQ(runs["gamma.comp"].size(), 30u);
}

TEST_F(ValidateTest, StrengthNeedsVariantsAndARange) {
    for (const char* args : {"--strength 3", "--variants --strength 0", "--variants --strength x",
                             "--variants --strength 3 --pairwise"}) {
        Outcome run = runHalfway(std::string("validate ") + args);
        EXPECT_EQ(run.code, 2) << args << ": " << run.err;
        EXPECT_EQ(run.err.rfind("halfway: ", 0), 0u) << args << ": " << run.err;
        EXPECT_NE(run.err.find("--strength"), std::string::npos) << args << ": " << run.err;
        EXPECT_EQ(run.out, "") << args;
    }
}

// The suite's `halfway validate --variants --strength 3` over the project's modules (the label
// `long`: minutes under the validation layer; .ci/run runs it): every triple of covered values
// occurs in a variant that passes, and so does every combination of the constants of
// forward.frag's per-light arithmetic, in far fewer variants than the full product.
TEST_F(ValidateTest, VariantsCoverEveryTripleAndCoupledCombination) {
    Outcome run = runHalfway("validate --variants --strength 3 --json");
    ASSERT_EQ(run.code, 0) << run.err << run.out.substr(0, 2000);
    auto report = nlohmann::json::parse(run.out);
    EXPECT_EQ(report["strength"], 3);
    const auto& covered = report["covered"];
    ASSERT_TRUE(covered.contains("forward.frag"));
    const auto& frag = covered["forward.frag"];
    EXPECT_EQ(frag["specular model"], nlohmann::json({0, 1}));
    EXPECT_EQ(frag["attenuation"], nlohmann::json({0, 1, 2}));
    EXPECT_EQ(frag["encode"], nlohmann::json({0, 1}));
    EXPECT_EQ(frag["transfer"], nlohmann::json({0, 1, 2, 3, 4}));
    EXPECT_EQ(frag["integer exponent"], nlohmann::json({0, 64}));
    EXPECT_EQ(frag["texture"], nlohmann::json({0, 1, 2, 3}));
    EXPECT_EQ(frag["write linear"], nlohmann::json({0, 1}));
    EXPECT_EQ(frag["light count"], nlohmann::json({0, 1, 2, 4, 16, 64}));
    EXPECT_EQ(frag["normal map"], nlohmann::json({0, 1}));
    EXPECT_EQ(frag["specular map"], nlohmann::json({0, 1}));
    const std::vector<std::string> perLight = {"specular model", "integer exponent", "attenuation",
                                               "light count", "view"};
    ASSERT_EQ(report["coupled"]["forward.frag"].size(), 1u) << report["coupled"];
    std::vector<std::string> coupled = report["coupled"]["forward.frag"][0];
    std::sort(coupled.begin(), coupled.end());
    std::vector<std::string> expected = perLight;
    std::sort(expected.begin(), expected.end());
    EXPECT_EQ(coupled, expected);

    auto runs = checkedRuns(report);
    std::size_t full = 1;
    for (const auto& [name, values] : frag.items())
        full *= values.size();
    EXPECT_LT(runs["forward.frag"].size() * 10, full)
        << "strength 3 is hardly smaller than the full sweep";
    for (const auto& [module, choices] : covered.items()) {
        std::vector<std::string> names;
        for (const auto& [name, values] : choices.items())
            names.push_back(name);
        for (std::size_t a = 0; a < names.size(); ++a)
            for (std::size_t b = a + 1; b < names.size(); ++b)
                for (std::size_t c = b + 1; c < names.size(); ++c)
                    for (const auto& gap :
                         missingCombinations(runs[module], choices, {names[a], names[b], names[c]}))
                        ADD_FAILURE() << module << ": no variant with " << names[a] << ", "
                                      << names[b] << ", " << names[c] << " = " << gap;
    }
    for (const auto& gap : missingCombinations(runs["forward.frag"], frag, perLight))
        ADD_FAILURE() << "forward.frag: no variant with the per-light constants = " << gap;
}

} // namespace
