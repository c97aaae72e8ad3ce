// The exercises as a learner meets them (`halfway exercise ...`): each starter fails and is
// named as the starter's mistake, a solution (kept here, not shipped) passes, every shader of
// each mistakes library is recognised as its own mistake, a hard-coded answer fails the other
// cases, and bad shaders, names and files are refused as documented.
#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "image/image.h"
#include "run_halfway.h"

namespace {

namespace fs = std::filesystem;

using halfway::test::Outcome;
using halfway::test::runHalfway;

const std::vector<std::string> kExercises = {
    "blinn-phong", "cutoff", "encode", "encode-once", "decode", "attenuation", "linear-maps"};

fs::path library(const std::string& exercise) {
    return fs::path(HALFWAY_SOURCE) / "exercises" / exercise;
}
std::string solution(const std::string& name) {
    return std::string(HALFWAY_SOURCE) + "/tests/data/exercises/" + name + ".fs";
}
std::string slurp(const fs::path& file) {
    std::ifstream in(file, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

class ExerciseTest : public halfway::test::ScratchTest {
  protected:
    // Every check of a test shares one cache: the mistakes are rendered by its first check.
    Outcome check(const std::string& exercise, const std::string& file,
                  const std::string& more = "") {
        return runHalfway("exercise check " + exercise + " " + file + " " + more,
                          "HALFWAY_CACHE_DIR=" + (dir_ / "cache").string());
    }
};

class EachExercise : public ExerciseTest, public ::testing::WithParamInterface<std::string> {};

// The solution passes every case; every shader of the library (the starter among them) fails
// and is named as the mistake it is, from its file's name.
TEST_P(EachExercise, SolutionPassesAndEveryMistakeIsNamed) {
    const std::string& exercise = GetParam();
    const Outcome pass = check(exercise, solution(exercise));
    ASSERT_EQ(pass.code, 0) << pass.out << pass.err;
    EXPECT_NE(pass.out.find("PASS: every case within 1 code"), std::string::npos) << pass.out;

    std::vector<fs::path> mistakes;
    for (const auto& entry : fs::directory_iterator(library(exercise)))
        mistakes.push_back(entry.path());
    std::sort(mistakes.begin(), mistakes.end());
    ASSERT_GE(mistakes.size(), 3u) << "a starter and at least two more mistakes";
    ASSERT_TRUE(std::count(mistakes.begin(), mistakes.end(), library(exercise) / "starter.fs"));
    // One run grades them all, a verdict a line.
    std::string files;
    for (const fs::path& mistake : mistakes)
        files += " " + mistake.string();
    const Outcome fail = check(exercise, files, "--json");
    ASSERT_EQ(fail.code, 4) << fail.out << fail.err;
    std::istringstream lines(fail.out);
    for (const fs::path& mistake : mistakes) {
        SCOPED_TRACE(mistake.string());
        std::string line;
        ASSERT_TRUE(std::getline(lines, line));
        const nlohmann::json verdict = nlohmann::json::parse(line);
        EXPECT_EQ(verdict["file"], mistake.string());
        EXPECT_FALSE(verdict["pass"].get<bool>());
        ASSERT_TRUE(verdict["mistake"].is_object()) << verdict.dump(1);
        EXPECT_EQ(verdict["mistake"]["id"], mistake.stem().string());
        EXPECT_EQ(verdict["mistake"]["codes"], 0);
        // The verdict names the case that fails with its figures.
        const auto& cases = verdict["cases"];
        EXPECT_TRUE(std::any_of(cases.begin(), cases.end(), [](const nlohmann::json& c) {
            return !c["pass"].get<bool>() && c["code_max"].get<int>() > 1 && c.contains("worst");
        }));
    }
}

INSTANTIATE_TEST_SUITE_P(Exercises, EachExercise, ::testing::ValuesIn(kExercises),
                         [](const auto& info) {
                             std::string name = info.param;
                             std::replace(name.begin(), name.end(), '-', '_');
                             return name;
                         });

TEST_F(ExerciseTest, ListNamesEveryExerciseAndEachHasItsFolder) {
    const Outcome list = runHalfway("exercise list");
    ASSERT_EQ(list.code, 0) << list.err;
    std::vector<std::string> folders;
    for (const auto& entry : fs::directory_iterator(fs::path(HALFWAY_SOURCE) / "exercises"))
        folders.push_back(entry.path().filename().string());
    std::sort(folders.begin(), folders.end());
    std::vector<std::string> expected = kExercises;
    std::sort(expected.begin(), expected.end());
    EXPECT_EQ(folders, expected);
    for (const std::string& e : kExercises)
        EXPECT_NE(("\n" + list.out).find("\n" + e + " "), std::string::npos) << e << list.out;
    // docs/exercises.md's table has a row for each, naming every mistake of its library.
    const std::string doc = slurp(fs::path(HALFWAY_SOURCE) / "docs" / "exercises.md");
    for (const std::string& e : kExercises) {
        const std::size_t row = doc.find("\n| `" + e + "` |");
        ASSERT_NE(row, std::string::npos) << e;
        const std::string line = doc.substr(row + 1, doc.find('\n', row + 1) - row - 1);
        for (const auto& entry : fs::directory_iterator(library(e)))
            EXPECT_NE(line.find("`" + entry.path().stem().string() + "`"), std::string::npos)
                << e << ": " << entry.path().stem() << " in " << line;
    }
}

TEST_F(ExerciseTest, StartWritesTheStarterAndNeverOverwrites) {
    const Outcome start = runHalfway("exercise start encode-once " + dir_.string());
    ASSERT_EQ(start.code, 0) << start.err;
    const fs::path written = dir_ / "encode-once.fs";
    EXPECT_EQ(slurp(written), slurp(library("encode-once") / "starter.fs"));
    EXPECT_NE(slurp(written).find("TODO"), std::string::npos);

    std::ofstream(written) << "// the learner's work\n";
    const Outcome again = runHalfway("exercise start encode-once " + dir_.string());
    EXPECT_EQ(again.code, 2);
    EXPECT_NE(again.err.find(written.string() + ": already exists"), std::string::npos)
        << again.err;
    EXPECT_EQ(slurp(written), "// the learner's work\n");

    const Outcome unknown = runHalfway("exercise start phong-blinn " + dir_.string());
    EXPECT_EQ(unknown.code, 2);
    EXPECT_NE(unknown.err.find("no exercise \"phong-blinn\" (the exercises: blinn-phong, "),
              std::string::npos)
        << unknown.err;
}

// The lecture's camera and exponent written in as constants: right for the lecture's image,
// wrong for the cases that move the camera or change the exponent.
TEST_F(ExerciseTest, AnAnswerHardCodedForOneImageFailsTheOtherCases) {
    const Outcome o = check("blinn-phong", solution("blinn-phong-hardcoded"), "--json");
    ASSERT_EQ(o.code, 4) << o.out << o.err;
    const nlohmann::json verdict = nlohmann::json::parse(o.out);
    std::map<std::string, bool> passed;
    for (const auto& c : verdict["cases"])
        passed[c["name"]] = c["pass"];
    EXPECT_TRUE(passed.at("lecture"));
    EXPECT_FALSE(passed.at("overhead"));
    EXPECT_FALSE(passed.at("exponent-8"));
    EXPECT_TRUE(verdict["mistake"].is_null());
    EXPECT_NE(verdict["hint"].get<std::string>().find("term is nearest that size"),
              std::string::npos)
        << verdict.dump(1);
}

// The text a learner reads, and the heat maps of --diff: one case below the other. The first
// check renders the mistakes' images, the second reads them from the cache and says the same.
TEST_F(ExerciseTest, TheVerdictNamesTheMistakeAndASecondCheckReadsTheCache) {
    const fs::path diff = dir_ / "diff.png";
    const std::string starter = (library("encode-once") / "starter.fs").string();
    const Outcome o = check("encode-once", starter, "--verbose --diff " + diff.string());
    ASSERT_EQ(o.code, 4) << o.out << o.err;
    EXPECT_NE(o.out.find("FAIL: your image matches \"encoded twice\" within 1 code on every "
                         "case: the framebuffer is sRGB, so the shader must not encode"),
              std::string::npos)
        << o.out;
    EXPECT_NE(o.out.find("worst pixel ("), std::string::npos) << o.out;
    EXPECT_NE(o.out.find("N.L "), std::string::npos) << o.out;
    EXPECT_NE(o.err.find("starter: rendered"), std::string::npos) << o.err;
    const halfway::image::Image8 map = halfway::image::readPng(diff);
    EXPECT_EQ(map.width, 640);
    EXPECT_EQ(map.height, 3 * 360);

    const Outcome second = check("encode-once", starter, "--verbose");
    ASSERT_EQ(second.code, 4) << second.err;
    EXPECT_EQ(second.err.find(": rendered"), std::string::npos) << second.err;
    EXPECT_NE(second.err.find("starter: cached in "), std::string::npos) << second.err;
    EXPECT_EQ(o.out, second.out);
}

// The reference's envelope is kept in the cache as its codes: a check that reads them says what
// one without a cache says (which works the envelope out where the codes differ), to the heat
// map; the first check with the cache writes them, the second reads them.
TEST_F(ExerciseTest, TheEnvelopeFromTheCacheGradesAsOneWorkedOutInTheCheck) {
    const std::string starter = (library("linear-maps") / "starter.fs").string();
    const auto checked = [&](const std::string& name, const std::string& env) {
        const fs::path diff = dir_ / (name + ".png");
        const Outcome o = runHalfway(
            "exercise check linear-maps " + starter + " --verbose --diff " + diff.string(), env);
        EXPECT_EQ(o.code, 4) << name << o.out << o.err;
        return std::pair{o, halfway::image::readPng(diff)};
    };
    const auto [alone, aloneMap] = checked("alone", "-u HALFWAY_CACHE_DIR -u XDG_CACHE_HOME HOME=");
    const std::string cache = "HALFWAY_CACHE_DIR=" + (dir_ / "cache").string();
    const auto [first, firstMap] = checked("first", cache);
    const auto [second, secondMap] = checked("second", cache);
    EXPECT_NE(first.err.find("envelope of lecture: worked out"), std::string::npos) << first.err;
    EXPECT_NE(second.err.find("envelope of lecture: cached in "), std::string::npos) << second.err;
    EXPECT_EQ(second.err.find("worked out"), std::string::npos) << second.err;
    EXPECT_EQ(alone.out, first.out);
    EXPECT_EQ(alone.out, second.out);
    EXPECT_EQ(aloneMap.rgba, firstMap.rgba);
    EXPECT_EQ(aloneMap.rgba, secondMap.rgba);
}

TEST_F(ExerciseTest, BadShadersAreRefusedOrFailWithTheirReason) {
    const fs::path bad = write("bad.fs", "#version 330 core\nout vec4 FragColor;\nvoid main() {\n"
                                         "    FragColor = vec4(undeclared, 1.0);\n}\n");
    const Outcome compile = check("encode", bad.string());
    EXPECT_EQ(compile.code, 2);
    EXPECT_NE(compile.err.find(bad.string() + ":4: 'undeclared' : undeclared identifier"),
              std::string::npos)
        << compile.err;
    EXPECT_TRUE(compile.out.empty()) << compile.out;

    const fs::path nan = write("nan.fs", "#version 330 core\nout vec4 FragColor;\n"
                                         "uniform vec3 viewPos;\nvoid main() {\n"
                                         "    FragColor = vec4(vec3(sqrt(-1.0 - "
                                         "dot(viewPos, viewPos))), 1.0);\n}\n");
    const Outcome n = check("encode", nan.string());
    EXPECT_EQ(n.code, 4) << n.out << n.err;
    EXPECT_NE(n.out.find("pixels are NaN or infinite, e.g. ("), std::string::npos) << n.out;

    const Outcome missing = check("encode", (dir_ / "missing.fs").string());
    EXPECT_EQ(missing.code, 2);
    EXPECT_NE(missing.err.find("missing.fs"), std::string::npos) << missing.err;
    const Outcome badDiff = check("encode", solution("encode"), "--diff map.exr");
    EXPECT_EQ(badDiff.code, 2);
    EXPECT_NE(badDiff.err.find("--diff"), std::string::npos) << badDiff.err;
}

} // namespace
