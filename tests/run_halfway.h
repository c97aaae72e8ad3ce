// Running the `halfway` binary from a test as a user would, capturing its exit code and streams.
#pragma once

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

namespace halfway::test {

struct Outcome {
    int code = -1;
    std::string out, err;
};

// Runs `halfway ARGS` (HALFWAY_BINARY) in the test's environment, with `env` ("NAME=VALUE ...")
// added; captures stdout and stderr. ctest runs tests in parallel processes: each test's
// streams go to a folder of its own.
inline Outcome runHalfway(const std::string& args, const std::string& env = "") {
    namespace fs = std::filesystem;
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    fs::path dir =
        fs::temp_directory_path() /
        ("halfway_cli_streams_" + std::string(info->test_suite_name()) + "_" + info->name());
    fs::create_directories(dir);
    fs::path outFile = dir / "stdout.txt", errFile = dir / "stderr.txt";
    std::string command = (env.empty() ? "" : "env " + env + " ") + std::string(HALFWAY_BINARY) +
                          " " + args + " >" + outFile.string() + " 2>" + errFile.string();
    int status = std::system(command.c_str());
    auto slurp = [](const fs::path& p) {
        std::ifstream in(p);
        return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
    };
    return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, slurp(outFile), slurp(errFile)};
}

// A test with a scratch folder of its own (named after the suite and test, so parallel ctest
// processes never share one), emptied before and removed after the test.
class ScratchTest : public ::testing::Test {
  protected:
    void SetUp() override {
        const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
        dir_ = std::filesystem::temp_directory_path() /
               ("halfway_" + std::string(info->test_suite_name()) + "_" + info->name());
        std::filesystem::remove_all(dir_);
        std::filesystem::create_directories(dir_);
    }
    void TearDown() override { std::filesystem::remove_all(dir_); }
    std::filesystem::path write(const std::string& name, const std::string& bytes) {
        std::filesystem::path p = dir_ / name;
        std::ofstream(p, std::ios::binary) << bytes;
        return p;
    }
    std::filesystem::path dir_;
};

} // namespace halfway::test
