// libFuzzer target: scene::parseScene on arbitrary bytes must return or throw
// halfway::Error(BadInput); any other outcome aborts, so that libFuzzer records the input.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string_view>

#include "base/error.h"
#include "scene/scene.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    try {
        halfway::scene::parseScene(std::string_view(reinterpret_cast<const char*>(data), size),
                                   "fuzz.json");
    } catch (const halfway::Error& e) {
        if (e.code() != halfway::ExitCode::BadInput) std::abort();
    }
    // Any other exception escapes, and libFuzzer reports it as a crash.
    return 0;
}
