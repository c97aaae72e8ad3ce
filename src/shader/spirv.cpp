// SPIR-V reading and writing, specialization and validation over SPIRV-Tools (linked as a library).
#include "shader/spirv.h"

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <functional>
#include <iterator>
#include <optional>
#include <regex>
#include <string_view>
#include <unordered_map>
#include <utility>

#include <spirv-tools/libspirv.hpp>
#include <spirv-tools/optimizer.hpp>
#include <spirv/unified1/spirv.hpp>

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
    std::vector<char> bytes;
    try { // libstdc++'s filebuf throws on a read error (EIO) whatever the stream's mask
        bytes.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
    } catch (const std::ios_base::failure&) {
        throwInput(file.string() + ": cannot read");
    }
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

void writeSpirv(const std::filesystem::path& file, const Words& words) {
    auto fail = [&] { throwIo(file.string() + ": cannot write: " + std::strerror(errno)); };
    std::FILE* out = std::fopen(file.c_str(), "wb");
    if (!out) fail();
    const bool written =
        std::fwrite(words.data(), sizeof(std::uint32_t), words.size(), out) == words.size();
    const int writeError = errno;
    const bool closed = std::fclose(out) == 0;
    if (!written) errno = writeError;
    if (!written || !closed) fail();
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

std::string toolsVersion() {
    return spvSoftwareVersionString();
}

namespace {

// Where each instruction starts, from the word counts alone; nullopt when a count is zero or
// runs past the end.
std::optional<std::vector<std::size_t>> instructionStarts(const Words& module) {
    std::vector<std::size_t> starts;
    for (std::size_t at = 5; at < module.size();) {
        const std::size_t count = module[at] >> 16;
        if (count == 0 || at + count > module.size()) return std::nullopt;
        starts.push_back(at);
        at += count;
    }
    return starts;
}

// A literal string operand from word `first` of the instruction at `at` (count words long).
std::string literal(const Words& module, std::size_t at, std::size_t count, std::size_t first) {
    std::string text;
    for (std::size_t w = at + first; w < at + count; ++w)
        for (int byte = 0; byte < 4; ++byte) {
            const char c = char((module[w] >> (8 * byte)) & 0xffu);
            if (c == '\0') return text;
            text += c;
        }
    return text;
}

// spvBinaryParse's message and the 1-based number of the instruction it stopped at; empty
// message when the words parse.
std::pair<std::string, std::size_t> parseFailure(const Words& module) {
    spv_context context = spvContextCreate(kTarget);
    spv_diagnostic diagnostic = nullptr;
    const spv_result_t result = spvBinaryParse(context, nullptr, module.data(), module.size(),
                                               nullptr, nullptr, &diagnostic);
    std::pair<std::string, std::size_t> out;
    if (result != SPV_SUCCESS) {
        out.first = diagnostic && diagnostic->error ? diagnostic->error : "does not parse";
        out.second = diagnostic ? diagnostic->position.index : 0;
    }
    spvDiagnosticDestroy(diagnostic);
    spvContextDestroy(context);
    return out;
}

// "Invalid opcode: 5999" → {"opcode", 5999}; "Invalid capability operand: 4473" →
// {"capability", 4473}: what the parser says it does not know.
std::optional<std::pair<std::string, std::uint32_t>> unknownIn(const std::string& message) {
    static const std::regex pattern("^Invalid (opcode|(.+) operand): ([0-9]+)$");
    std::smatch match;
    if (!std::regex_match(message, match, pattern)) return std::nullopt;
    const std::string kind = match[2].matched ? match[2].str() : "opcode";
    return std::pair{kind, std::uint32_t(std::stoul(match[3].str()))};
}

// Whether SPIRV-Tools recognizes extension `name`: its validator warns "Found unrecognized
// extension" on a minimal module declaring it.
bool knownExtension(const std::string& name) {
    Words probe = {kMagic,
                   0x00010600u,
                   0,
                   1,
                   0,
                   (2u << 16) | spv::OpCapability,
                   std::uint32_t(spv::CapabilityShader)};
    std::vector<std::uint32_t> text(name.size() / 4 + 1, 0); // NUL-terminated, packed
    for (std::size_t i = 0; i < name.size(); ++i)
        text[i / 4] |= std::uint32_t(std::uint8_t(name[i])) << (8 * (i % 4));
    probe.push_back((std::uint32_t(1 + text.size()) << 16) | spv::OpExtension);
    probe.insert(probe.end(), text.begin(), text.end());
    probe.insert(probe.end(), {(3u << 16) | spv::OpMemoryModel, spv::AddressingModelLogical,
                               spv::MemoryModelGLSL450});
    spvtools::SpirvTools tools(SPV_ENV_UNIVERSAL_1_6);
    bool unrecognized = false;
    tools.SetMessageConsumer([&](spv_message_level_t, const char*, const spv_position_t&,
                                 const char* message) {
        unrecognized = unrecognized || std::string_view(message).find("unrecognized extension") !=
                                           std::string_view::npos;
    });
    tools.Validate(probe); // the module lacks an entry point; only the warning matters
    return !unrecognized;
}

} // namespace

KnownPart knownPart(const Words& module) {
    KnownPart out{.words = module};
    auto starts = instructionStarts(module);
    if (module.size() < 5 || !starts) return out;
    for (std::size_t at : *starts)
        if ((module[at] & 0xffffu) == spv::OpExtension) {
            std::string name = literal(module, at, module[at] >> 16, 1);
            if (!knownExtension(name)) out.unknown.push_back("extension " + name);
        }
    // Each refusal names one instruction (1-based): note what it did not know, drop the
    // instruction and parse again. The number must appear in it, or the parse failed for
    // another reason (validate() then reports it).
    for (int round = 0; round < 256; ++round) {
        auto [message, number] = parseFailure(out.words);
        if (message.empty()) break;
        auto unknown = unknownIn(message);
        if (!unknown || number == 0 || number > starts->size()) break;
        const std::size_t at = (*starts)[number - 1], count = out.words[at] >> 16;
        const bool opcode = unknown->first == "opcode";
        if (opcode ? (out.words[at] & 0xffffu) != unknown->second
                   : std::find(out.words.begin() + std::ptrdiff_t(at) + 1,
                               out.words.begin() + std::ptrdiff_t(at + count),
                               unknown->second) == out.words.begin() + std::ptrdiff_t(at + count))
            break;
        const std::string item = unknown->first + " " + std::to_string(unknown->second);
        if (std::find(out.unknown.begin(), out.unknown.end(), item) == out.unknown.end())
            out.unknown.push_back(item);
        out.words.erase(out.words.begin() + std::ptrdiff_t(at),
                        out.words.begin() + std::ptrdiff_t(at + count));
        out.stripped = true;
        starts = instructionStarts(out.words);
        if (!starts) break;
    }
    return out;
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
