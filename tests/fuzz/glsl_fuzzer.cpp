// libFuzzer target: shader::compileGlsl on arbitrary bytes as a fragment stage or, split at the
// marker line, as a vertex and a fragment stage, then on every module that compiles
// shader::reflect, the names check of a learner's shader (render::checkNames) and its
// relocation by name (shader::relocate), reflected again where still valid. Each must return or
// throw halfway::Error(BadInput); any other outcome aborts, so that libFuzzer records the input.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>
#include <string_view>
#include <vector>

#include "base/error.h"
#include "render/shader_names.h"
#include "shader/glsl.h"
#include "shader/named_interface.h"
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
        // Without the child that looks for the rest of a failed stage's errors: a fork per
        // input would slow the fuzzer down, and its crashes stay in the child anyway.
        for (const GlslModule& module : compileGlsl(stages, {.everyError = false})) {
            reflect(module.words, "fuzz.spv");
            // The names check, and the module relocated as halfway relocates a learner's: every
            // block, sampler and varying moved; what is still valid must reflect again.
            halfway::render::checkNames(module.words, "fuzz", std::string(input));
            const NamedInterface names = reflectNamed(module.words, "fuzz.spv");
            Relocation relocation;
            std::uint32_t binding = 0, location = 0;
            for (const NamedBlock& block : names.uniformBlocks)
                relocation.descriptors[block.variable] = {2, binding++};
            for (const NamedResource& resource : names.resources)
                relocation.descriptors[resource.variable] = {1, binding++};
            for (const auto* list : {&names.inputs, &names.outputs})
                for (const NamedVarying& v : *list) {
                    if (v.inBlock) {
                        relocation.variableLocations[v.variable] = ~0u;
                        relocation.memberLocations[{v.blockType, v.member}] = location;
                    } else {
                        relocation.variableLocations[v.variable] = location;
                    }
                    location += v.type.columns * (v.type.arraySize ? v.type.arraySize : 1);
                }
            const Words moved = relocate(module.words, relocation);
            if (validate(moved).empty()) reflectNamed(moved, "fuzz.spv");
        }
    } catch (const halfway::Error& e) {
        if (e.code() != halfway::ExitCode::BadInput) std::abort();
    }
    // Any other exception escapes, and libFuzzer reports it as a crash.
    return 0;
}
