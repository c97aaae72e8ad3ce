// Writing SPIR-V: every write error is reported with the file's name (a full disk shows only when
// the file is closed, so the close is checked too). Reflecting: words that are not a valid module
// are refused with one line naming the module, before SPIRV-Cross sees them.
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include "base/error.h"
#include "shader/reflect.h"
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

void expectReflectError(const halfway::shader::Words& words, const std::string& reason) {
    try {
        halfway::shader::reflect(words, "probe.spv");
        ADD_FAILURE() << "no error for " << reason;
    } catch (const Error& e) {
        EXPECT_EQ(e.code(), ExitCode::BadInput);
        const std::string message = e.what();
        EXPECT_EQ(message.rfind("probe.spv: " + reason, 0), 0u) << message;
        EXPECT_EQ(message.find('\n'), std::string::npos) << message;
    }
}

// A header alone splits into instructions (none) but declares no capability or memory model.
TEST(SpirvTest, ReflectRefusesAnInvalidModule) {
    expectReflectError(kModule, "cannot be reflected, SPIRV-Cross needs a valid module (");
}

// An instruction claiming more words than the module holds.
TEST(SpirvTest, ReflectRefusesWordsThatDoNotParse) {
    halfway::shader::Words words = kModule;
    words.push_back((9u << 16) | 17u); // OpCapability of 9 words, 1 present
    expectReflectError(words, "does not parse as SPIR-V (");
}

} // namespace
