// libFuzzer target: image::loadTexture on arbitrary bytes (PNG, JPEG, OpenEXR: the seed corpus
// and the magic numbers steer it) must return or throw halfway::Error(BadInput).
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include "base/error.h"
#include "image/image.h"

namespace {

// image.h has no in-memory entry point, so each input goes through one file per process.
const std::filesystem::path& inputFile() {
    static const std::filesystem::path file =
        std::filesystem::temp_directory_path() /
        ("halfway_texture_fuzz_" + std::to_string(::getpid()));
    return file;
}

} // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    std::ofstream(inputFile(), std::ios::binary | std::ios::trunc)
        .write(reinterpret_cast<const char*>(data), std::streamsize(size));
    try {
        halfway::image::loadTexture(inputFile());
    } catch (const halfway::Error& e) {
        if (e.code() != halfway::ExitCode::BadInput) std::abort();
    }
    return 0;
}
