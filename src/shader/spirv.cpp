// SPIR-V reading, specialization and validation over SPIRV-Tools (linked as a library).
#include "shader/spirv.h"

#include <cstring>
#include <fstream>
#include <functional>
#include <iterator>
#include <string_view>
#include <unordered_map>

#include <spirv-tools/libspirv.hpp>
#include <spirv-tools/optimizer.hpp>

#include "base/error.h"

namespace halfway::shader {

constexpr spv_target_env kTarget = SPV_ENV_VULKAN_1_3;
constexpr std::uint32_t kMagic = 0x07230203u;

Words readSpirv(const std::filesystem::path& file) {
    std::error_code ec;
    if (std::filesystem::is_directory(file, ec))
        throwInput(file.string() + ": is a folder, not a SPIR-V module");
    if (!std::filesystem::is_regular_file(file, ec))
        throwInput(file.string() + ": no such SPIR-V file");
    std::ifstream in(file, std::ios::binary);
    std::vector<char> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    if (in.bad()) throwInput(file.string() + ": cannot read");
    if (bytes.empty()) throwInput(file.string() + ": empty file, not a SPIR-V module");
    // Source passed by mistake is the likely text input; say so rather than "wrong magic".
    std::string_view head(bytes.data(), std::min<std::size_t>(bytes.size(), 64));
    if (head.starts_with("#version") || head.starts_with("//") || head.starts_with("/*"))
        throwInput(file.string() + ": GLSL source, not SPIR-V (compile it with glslangValidator)");
    if (bytes.size() >= 4 && std::memcmp(bytes.data(), &kMagic, 4) != 0)
        throwInput(file.string() + ": not a SPIR-V module (wrong magic number)");
    if (bytes.size() % 4 != 0)
        throwInput(file.string() + ": " + std::to_string(bytes.size()) +
                   " bytes is not a whole number of 32-bit words (truncated SPIR-V?)");
    Words words(bytes.size() / 4);
    std::memcpy(words.data(), bytes.data(), bytes.size());
    if (words[0] != kMagic)
        throwInput(file.string() + ": not a SPIR-V module (wrong magic number)");
    if (words.size() < 5) throwInput(file.string() + ": truncated SPIR-V (no complete header)");
    return words;
}

namespace {

// Runs the passes `add` registers; throws Error(Internal) naming `name` with the optimizer's
// messages when it fails.
Words runOptimizer(const Words& module, const std::string& name, const char* what,
                   const std::function<void(spvtools::Optimizer&)>& add) {
    spvtools::Optimizer optimizer(kTarget);
    std::string messages;
    optimizer.SetMessageConsumer([&](spv_message_level_t, const char*, const spv_position_t&,
                                     const char* text) { messages += std::string(text) + "; "; });
    add(optimizer);
    Words out;
    if (!optimizer.Run(module.data(), module.size(), &out))
        throwIo(name + ": " + what + " the module failed: " + messages);
    return out;
}

} // namespace

Words specialize(const Words& module, std::span<const SpecValue> values, const std::string& name) {
    std::unordered_map<std::uint32_t, std::vector<std::uint32_t>> defaults;
    for (const SpecValue& v : values)
        defaults[v.id] = {v.bits};
    return runOptimizer(module, name, "specializing", [&](spvtools::Optimizer& optimizer) {
        optimizer.RegisterPass(spvtools::CreateSetSpecConstantDefaultValuePass(defaults))
            .RegisterPass(spvtools::CreateFreezeSpecConstantValuePass())
            .RegisterPass(spvtools::CreateFoldSpecConstantOpAndCompositePass())
            .RegisterPerformancePasses()
            .RegisterPass(spvtools::CreateRemoveUnusedInterfaceVariablesPass());
    });
}

Words optimize(const Words& module, const std::string& name) {
    return runOptimizer(module, name, "optimizing", [](spvtools::Optimizer& optimizer) {
        optimizer.RegisterPerformancePasses();
    });
}

std::string validate(const Words& module) {
    spvtools::SpirvTools tools(kTarget);
    std::string messages;
    tools.SetMessageConsumer(
        [&](spv_message_level_t, const char*, const spv_position_t& position, const char* text) {
            messages += "instruction " + std::to_string(position.index) + ": " + text;
        });
    return tools.Validate(module) ? std::string() : messages;
}

} // namespace halfway::shader
