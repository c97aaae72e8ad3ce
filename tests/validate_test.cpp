// `halfway validate`: the project's modules pass, bad inputs get one-line messages and exit 2,
// fixtures that drift from render/pipeline_interface.h are caught, --variants covers its claims.
#include <filesystem>
#include <fstream>
#include <set>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "run_halfway.h"

namespace {

namespace fs = std::filesystem;
using halfway::test::Outcome;
using halfway::test::runHalfway;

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
    expectMessage(runHalfway("validate " + file.string()), file,
                  {"vertex shader", "forward.frag must be a fragment shader"});
}

TEST_F(ValidateTest, GlslSourceByMistake) {
    auto file = write("forward.frag", slurp(fs::path(HALFWAY_SHADER_DIR) / "forward.frag"));
    expectMessage(runHalfway("validate " + file.string()), file, {"GLSL source"});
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
    expectMessage(runHalfway("validate " + file.string()), file,
                  {"interface differs", "set 1 binding 0 is missing",
                   "set 1 binding 5 (combined image sampler) is not in halfway's layout"});
}

TEST_F(ValidateTest, WrongDescriptorTypeIsCaught) {
    auto file =
        compileEdited("forward.vert", "std140) uniform Frame", "std430) readonly buffer Frame");
    expectMessage(runHalfway("validate " + file.string()), file,
                  {"set 0 binding 0 is storage buffer, expected uniform buffer"});
}

TEST_F(ValidateTest, MissingSpecConstantIsCaught) {
    auto file =
        compileEdited("forward.frag", "layout(constant_id = HW_SPEC_WRITE_LINEAR) const", "const");
    expectMessage(runHalfway("validate " + file.string()), file,
                  {"specialization constant 6 is missing (expected bool default 0)"});
}

TEST_F(ValidateTest, WrongSpecDefaultIsCaught) {
    auto file =
        compileEdited("forward.frag", "const int kAttenuation = 2;", "const int kAttenuation = 1;");
    expectMessage(runHalfway("validate " + file.string()), file,
                  {"specialization constant 2 is int default 1, expected int default 2"});
}

TEST_F(ValidateTest, WrongPushConstantSizeIsCaught) {
    auto file =
        compileEdited("gamma.comp", "float gammaValue;", "float gammaValue;\n    float extra;");
    expectMessage(runHalfway("validate " + file.string()), file,
                  {"push-constant block is 16 bytes, expected 12"});
}

TEST_F(ValidateTest, WrongOutputIsCaught) {
    auto file = compileEdited("forward.vert", "flat out int outObject", "flat out uint outObject");
    expectMessage(runHalfway("validate " + file.string()), file,
                  {"output location 2 is uint, expected int"});
}

// Every combination of the values --variants says it covered is run exactly once and passes;
// this is the suite's `halfway validate --variants` run over the project's modules.
TEST_F(ValidateTest, VariantsCoverEveryClaimedCombination) {
    Outcome run = runHalfway("validate --variants --json");
    ASSERT_EQ(run.code, 0) << run.err << run.out.substr(0, 2000);
    auto report = nlohmann::json::parse(run.out);
    const auto& covered = report["covered"];
    ASSERT_TRUE(covered.contains("forward.frag"));
    const auto& frag = covered["forward.frag"];
    EXPECT_EQ(frag["specular model"], nlohmann::json({0, 1}));
    EXPECT_EQ(frag["attenuation"], nlohmann::json({0, 1, 2}));
    EXPECT_EQ(frag["encode"], nlohmann::json({0, 1}));
    EXPECT_EQ(frag["transfer"], nlohmann::json({0, 1, 2, 3}));
    EXPECT_EQ(frag["integer exponent"], nlohmann::json({0, 64}));
    EXPECT_EQ(frag["texture"], nlohmann::json({0, 1, 2}));
    EXPECT_EQ(frag["write linear"], nlohmann::json({0, 1}));
    EXPECT_EQ(frag["light count"], nlohmann::json({0, 1, 2, 4, 16, 64}));
    for (const auto& [module, choices] : covered.items()) {
        std::size_t expected = 1;
        for (const auto& [name, values] : choices.items())
            expected *= values.size();
        std::set<std::string> seen;
        for (const auto& v : report["variants"]) {
            if (v["module"] != module) continue;
            EXPECT_TRUE(v["ok"].get<bool>()) << v.dump();
            for (const auto& [name, value] : v["constants"].items()) {
                const auto& claimed = choices[name];
                EXPECT_NE(std::find(claimed.begin(), claimed.end(), value), claimed.end())
                    << module << " " << name << "=" << value << " not in " << claimed;
            }
            EXPECT_TRUE(seen.insert(v["constants"].dump()).second)
                << "run twice: " << v["constants"];
        }
        EXPECT_EQ(seen.size(), expected) << module;
    }
}

} // namespace
