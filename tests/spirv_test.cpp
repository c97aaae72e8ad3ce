// Writing SPIR-V: every write error is reported with the file's name (a full disk shows only when
// the file is closed, so the close is checked too).
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include "base/error.h"
#include "shader/spirv.h"

namespace {

namespace fs = std::filesystem;
using halfway::Error;
using halfway::ExitCode;

const halfway::shader::Words kModule = {0x07230203u, 0x00010600u, 0, 1, 0};

void expectWriteError(const fs::path& file, const std::string& reason) {
    try {
        halfway::shader::writeSpirv(file, kModule);
        ADD_FAILURE() << file << ": no error";
    } catch (const Error& e) {
        EXPECT_EQ(e.code(), ExitCode::Internal);
        const std::string message = e.what();
        EXPECT_EQ(message.rfind(file.string() + ": cannot write", 0), 0u) << message;
        EXPECT_NE(message.find(reason), std::string::npos) << message;
        EXPECT_EQ(message.find('\n'), std::string::npos) << message;
    }
}

// /dev/full opens, takes the buffered write and fails at the flush: before writeSpirv, the
// writer validate --optimize used checked only the open and reported nothing here.
TEST(SpirvTest, FullDiskIsAnError) {
    ASSERT_TRUE(fs::exists("/dev/full"));
    expectWriteError("/dev/full", "No space left on device");
}

TEST(SpirvTest, MissingFolderIsAnError) {
    expectWriteError(fs::temp_directory_path() / "halfway_no_such_folder" / "x.spv",
                     "No such file or directory");
}

TEST(SpirvTest, WrittenModuleReadsBack) {
    const fs::path file = fs::temp_directory_path() / "halfway_spirv_test_module.spv";
    halfway::shader::writeSpirv(file, kModule);
    EXPECT_EQ(halfway::shader::readSpirv(file), kModule);
    fs::remove(file);
}

} // namespace
