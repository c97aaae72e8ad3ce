// libFuzzer target: shader::compileGlsl on arbitrary bytes as a fragment stage or, split at the
// marker line, as a vertex and a fragment stage, then shader::reflect on every module that
// compiles. Both must return or throw halfway::Error(BadInput); any other outcome aborts, so
// that libFuzzer records the input.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>
#include <string_view>
#include <vector>

#include "base/error.h"
#include "shader/glsl.h"
#include "shader/reflect.h"

namespace {

// The seeds in corpus/glsl/ that are pairs hold it between their stages.
constexpr std::string_view kMarker = "//--fragment--\n";

} // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    using namespace halfway::shader;
    const std::string_view input(reinterpret_cast<const char*>(data), size);
    std::vector<GlslSource> stages;
    if (const std::size_t at = input.find(kMarker); at != std::string_view::npos) {
        stages.push_back({GlslStage::Vertex, "fuzz.vert", std::string(input.substr(0, at))});
        stages.push_back(
            {GlslStage::Fragment, "fuzz.frag", std::string(input.substr(at + kMarker.size()))});
    } else {
        stages.push_back({GlslStage::Fragment, "fuzz.frag", std::string(input)});
    }
    try {
        for (const GlslModule& module : compileGlsl(stages))
            reflect(module.words, "fuzz.spv");
    } catch (const halfway::Error& e) {
        if (e.code() != halfway::ExitCode::BadInput) std::abort();
    }
    // Any other exception escapes, and libFuzzer reports it as a crash.
    return 0;
}
