// The run-time GLSL compiler over glslang's C++ API: the stages parsed, linked as one program,
// their interfaces mapped across stages, SPIR-V generated and checked, and glslang's info logs
// turned into "FILE:LINE: message" lines.
#include "shader/glsl.h"

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <chrono>
#include <climits>
#include <cstring>
#include <fstream>
#include <iterator>
#include <map>
#include <memory>
#include <optional>
#include <sstream>
#include <string_view>
#include <utility>

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <glslang/MachineIndependent/iomapper.h>
#include <glslang/Public/ResourceLimits.h>
#include <glslang/Public/ShaderLang.h>
#include <glslang/SPIRV/GlslangToSpv.h>

#include "base/error.h"
#include "base/text.h"

namespace halfway::shader {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

// Without a #version line glslang assumes ES 100, as glslangValidator does.
constexpr int kDefaultVersion = 100;
// Vulkan's rules (with the relaxed ones set on each shader). glslang stops a stage at its first
// error; its cascading mode (EShMsgCascadingErrors) goes on and reports the rest, but glslang 12
// can crash in it (with the relaxed rules, on a uniform declared after a use of its name), so it
// runs only in a child process (everyErrorLog).
constexpr EShMessages kMessages = EShMessages(EShMsgSpvRules | EShMsgVulkanRules);
// How long the child that looks for the rest of a stage's errors may take.
constexpr int kEveryErrorMilliseconds = 2000;
// The learner's file need not enable #include itself. The preamble is a string of its own before
// theirs, and glslang counts lines per string, so their line numbers are unchanged.
constexpr const char* kPreamble = "#extension GL_GOOGLE_include_directive : require\n";
// Deeper than any real nesting; stops a file that includes itself.
constexpr std::size_t kMaxIncludeDepth = 32;
// glslang takes a string's length as an int.
constexpr std::size_t kMaxSourceBytes = INT_MAX / 2;

// glslang's process-wide set-up, once. A function-local static is initialized once even when two
// threads get here together. After it, compiles on several threads at a time are glslang's
// design: each thread parses into pools of its own, and the built-in symbol tables shared by all
// are made under glslang's global lock. So no lock is taken here.
void initializeGlslang() {
    static const bool initialized = glslang::InitializeProcess();
    if (!initialized) throwIo("glslang: process initialization failed");
}

EShLanguage languageOf(GlslStage stage) {
    switch (stage) {
    case GlslStage::Vertex:
        return EShLangVertex;
    case GlslStage::Fragment:
        return EShLangFragment;
    case GlslStage::Compute:
        return EShLangCompute;
    }
    throwIo("glsl: unknown stage " + std::to_string(int(stage)));
}

// The file's bytes; nullopt when it is not a regular file or cannot be read.
std::optional<std::string> readText(const fs::path& file) {
    std::error_code ec;
    if (!fs::is_regular_file(file, ec)) return std::nullopt;
    std::ifstream in(file, std::ios::binary);
    if (!in) return std::nullopt;
    std::string text;
    try { // libstdc++'s filebuf throws on a read error (EIO) whatever the stream's mask
        text.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
    } catch (const std::ios_base::failure&) {
        return std::nullopt;
    }
    if (in.bad()) return std::nullopt;
    return text;
}

std::string trimmed(std::string_view text) {
    const auto space = [](char c) { return std::isspace(static_cast<unsigned char>(c)) != 0; };
    while (!text.empty() && space(text.front()))
        text.remove_prefix(1);
    while (!text.empty() && space(text.back()))
        text.remove_suffix(1);
    return std::string(text);
}

// Resolves #include for glslang: "name" beside the including file (glslang then asks
// includeSystem), <name> in the system folders. Every file it hands out is remembered, so that
// the messages about it can be told from the message text.
class Includer : public glslang::TShader::Includer {
  public:
    explicit Includer(const std::vector<fs::path>& systemIncludes)
        : systemIncludes_(systemIncludes) {}

    IncludeResult* includeLocal(const char* header, const char* includer,
                                std::size_t depth) override {
        if (depth > kMaxIncludeDepth) return tooDeep();
        const fs::path file = (fs::path(includer).parent_path() / header).lexically_normal();
        if (IncludeResult* result = found(file)) return result;
        // glslang asks includeSystem next, for the same header; its message says both places.
        missedBeside_ = fs::path(includer).parent_path();
        missedHeader_ = header;
        return nullptr;
    }

    IncludeResult* includeSystem(const char* header, const char* /*includer*/,
                                 std::size_t depth) override {
        if (depth > kMaxIncludeDepth) return tooDeep();
        for (const fs::path& folder : systemIncludes_)
            if (IncludeResult* result = found((folder / header).lexically_normal())) return result;
        std::vector<std::string> places;
        if (missedHeader_ == header)
            places.push_back(missedBeside_.empty() ? std::string("./") : missedBeside_.string());
        for (const fs::path& folder : systemIncludes_)
            places.push_back(folder.string());
        missedHeader_.clear();
        return failure(places.empty() ? "no such file (no include folders were given)"
                                      : "no such file in " + joined(places, ", "));
    }

    void releaseInclude(IncludeResult* result) override {
        if (!result) return;
        delete static_cast<std::string*>(result->userData);
        delete result;
    }

    const std::vector<std::string>& names() const { return names_; }

  private:
    IncludeResult* found(const fs::path& file) {
        std::optional<std::string> text = readText(file);
        if (!text) return nullptr;
        const std::string name = file.string();
        // glslang writes the name into a #line directive between double quotes.
        if (name.find('"') != std::string::npos)
            return failure("the path " + name + " holds a double quote");
        if (std::find(names_.begin(), names_.end(), name) == names_.end()) names_.push_back(name);
        auto* data = new std::string(std::move(*text));
        return new IncludeResult(name, data->data(), data->size(), data);
    }

    // A result with no name is a failure, and its text is glslang's message.
    IncludeResult* failure(std::string message) {
        auto* data = new std::string(std::move(message));
        return new IncludeResult("", data->data(), data->size(), data);
    }

    IncludeResult* tooDeep() {
        return failure("nested more than " + std::to_string(kMaxIncludeDepth) +
                       " deep (a file that includes itself?)");
    }

    const std::vector<fs::path>& systemIncludes_;
    std::vector<std::string> names_;
    fs::path missedBeside_;
    std::string missedHeader_;
};

// The messages of one compile, errors and warnings apart, each once, in the order glslang gave.
class Report {
  public:
    explicit Report(std::span<const GlslSource> stages) {
        for (const GlslSource& source : stages)
            stageFiles_.push_back({toString(source.stage), source.path.string()});
    }

    // One info log. `files` are those a message without a place is about (the shader's file
    // for its compile, every file for the link); `failed`: whether the step failed, which
    // decides a line glslang gave no severity. `firstErrorOnly`: a stage's compile, which
    // glslang ends at the first error it places in a file; what it says after that is about
    // its early end ("compilation terminated", or, when the error was in an included file, the
    // including file read on from the middle of a declaration), not about the learner's code.
    void addLog(std::string_view log, const std::vector<std::string>& names,
                const std::vector<std::string>& files, bool failed, bool firstErrorOnly = false) {
        // The message being read: glslang continues some on indented lines.
        bool open = false, error = false, placedError = false;
        std::string body;
        const auto flush = [&] {
            if (!open) return;
            open = false;
            bool placed = false;
            std::string line = place(body, names, files, placed);
            if (error && placed) {
                // After an error glslang may add "compilation terminated", which says nothing.
                if (placedError &&
                    (firstErrorOnly || line.find("compilation terminated") != std::string::npos))
                    return;
                placedError = true;
            }
            add(error, std::move(line));
        };
        std::size_t start = 0;
        while (start < log.size()) {
            const std::size_t end = std::min(log.find('\n', start), log.size());
            const std::string_view line = log.substr(start, end - start);
            start = end + 1;
            if (trimmed(line).empty()) continue;
            if (std::optional<std::pair<bool, std::string>> opened = opening(line)) {
                flush();
                open = !isSummary(opened->second);
                error = opened->first;
                body = std::move(opened->second);
            } else if (open && std::isspace(static_cast<unsigned char>(line.front()))) {
                body += " " + trimmed(line); // "Types must match:" and its lines
            } else {
                flush();
                open = true;
                error = failed;
                body = trimmed(line);
            }
        }
        flush();
    }

    // SPIR-V generation's messages ("error: ...", "warning: ...", "TBD functionality: ...").
    void addSpirvLog(const std::string& log, const std::string& file) {
        std::size_t start = 0;
        while (start < log.size()) {
            const std::size_t end = std::min(log.find('\n', start), log.size());
            const std::string line = trimmed(std::string_view(log).substr(start, end - start));
            start = end + 1;
            if (!line.empty()) add(line.starts_with("error:"), file + ": " + line);
        }
    }

    void add(bool error, std::string line) {
        std::vector<std::string>& list = error ? errors_ : warnings_;
        if (std::find(list.begin(), list.end(), line) == list.end())
            list.push_back(std::move(line));
    }

    bool failed() const { return !errors_.empty(); }
    std::size_t errorCount() const { return errors_.size(); }
    const std::vector<std::string>& warnings() const { return warnings_; }

    [[noreturn]] void fail() const {
        std::vector<std::string> lines = errors_;
        lines.insert(lines.end(), warnings_.begin(), warnings_.end());
        throwInput(joined(lines, "\n"));
    }

    std::vector<std::string> allFiles() const {
        std::vector<std::string> files;
        for (const auto& [stage, file] : stageFiles_)
            files.push_back(file);
        return files;
    }

  private:
    // "ERROR: rest" and the like: whether it is an error, and the rest.
    static std::optional<std::pair<bool, std::string>> opening(std::string_view line) {
        static constexpr std::pair<std::string_view, bool> kPrefixes[] = {
            {"ERROR: ", true},         {"INTERNAL ERROR: ", true}, {"UNIMPLEMENTED: ", true},
            {"UNKNOWN ERROR: ", true}, {"WARNING: ", false},       {"NOTE: ", false},
        };
        for (const auto& [prefix, error] : kPrefixes)
            if (line.starts_with(prefix))
                return std::pair{error, trimmed(line.substr(prefix.size()))};
        return std::nullopt;
    }

    // glslang's counts ("2 compilation errors.  No code generated.") say nothing of their own.
    static bool isSummary(const std::string& body) {
        std::size_t digits = 0;
        while (digits < body.size() && std::isdigit(static_cast<unsigned char>(body[digits])))
            ++digits;
        if (digits > 0 && body.compare(digits, 20, " compilation errors.") == 0) return true;
        return body.starts_with("No errors.") ||
               body.starts_with("Not all shaders have valid object code");
    }

    // "NAME:LINE: 'token' : reason" with NAME one of `names` (longest first: a name may hold
    // another and colons), or "Linking STAGE stage: reason", or a bare reason.
    std::string place(const std::string& body, const std::vector<std::string>& names,
                      const std::vector<std::string>& files, bool& placed) const {
        placed = false;
        std::vector<std::string> sorted = names;
        std::sort(sorted.begin(), sorted.end(),
                  [](const std::string& a, const std::string& b) { return a.size() > b.size(); });
        for (const std::string& name : sorted) {
            if (!body.starts_with(name + ":")) continue;
            std::size_t at = name.size() + 1, digits = at;
            while (digits < body.size() && std::isdigit(static_cast<unsigned char>(body[digits])))
                ++digits;
            if (digits == at || body.compare(digits, 2, ": ") != 0) continue;
            placed = true;
            return name + ":" + body.substr(at, digits - at) + ": " +
                   reason(body.substr(digits + 2));
        }
        if (std::optional<std::string> linked = linking(body)) return *linked;
        return joined(files, ", ") + ": " + reason(body);
    }

    // "Linking fragment stage: reason", "Linking vertex and fragment stages: reason" (glslang
    // says "unknown stage" for the uniforms all stages share): the files of the stages named.
    std::optional<std::string> linking(const std::string& body) const {
        if (!body.starts_with("Linking ")) return std::nullopt;
        const std::size_t colon = body.find(": ");
        if (colon == std::string::npos) return std::nullopt;
        const std::string what = body.substr(8, colon - 8);
        std::vector<std::string> files;
        for (const auto& [stage, file] : stageFiles_) {
            const bool alone = what == stage + " stage";
            const bool first = what.starts_with(stage + " and ") && what.ends_with(" stages");
            const bool second = what.ends_with(" and " + stage + " stages");
            if (alone || first || second) files.push_back(file);
        }
        if (files.empty()) files = allFiles();
        return joined(files, ", ") + ": " + reason(body.substr(colon + 2));
    }

    // glslang's "'token' : reason extra" with the empty token's "'' : ", the spaces around and
    // the second space some reasons start with dropped.
    static std::string reason(const std::string& text) {
        std::string out = trimmed(text);
        if (out.starts_with("'' :")) return trimmed(out.substr(4));
        if (out.starts_with("'"))
            if (const std::size_t at = out.find("' :  ", 1); at != std::string::npos)
                out.erase(at + 4, 1);
        return out;
    }

    std::vector<std::pair<std::string, std::string>> stageFiles_; // stage name, file
    std::vector<std::string> errors_, warnings_;
};

// ---- A guard against glslang 12's crash on a loose uniform redeclared --------------------------
//
// With the relaxed rules glslang moves each loose uniform into gl_DefaultUniformBlock. When the
// name is already declared at global scope with another type (`uniform vec3 lightPos;` and later
// `uniform float lightPos;`, or a global variable or struct of that name first), glslang 12
// dereferences a null field name while it words the error, and the process dies (fixed in
// glslang 14, commit 1dde7113b). So a stage's text as glslang's preprocessor gives it (macros
// expanded, includes inlined) is scanned for that first, and it is reported in glslang's stead.

bool isIdentifierStart(char c) {
    return std::isalpha(static_cast<unsigned char>(c)) || c == '_';
}
bool isIdentifierPart(char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || c == '_';
}

struct Token {
    std::string text;
    std::string file;
    long line = 0;
};

// The tokens of glslang's preprocessed text, each with the file and line it came from. glslang
// writes the preamble's lines first, then the learner's line L on its line L + preambleLines;
// after a "#line N" line (an include's start and end, or the learner's own) the next line is N,
// or N + 1 before #version 330 and 300 es, where #line numbers the directive's own line.
std::vector<Token> preprocessedTokens(std::string_view text, const std::string& file,
                                      long preambleLines) {
    std::vector<Token> tokens;
    std::string current = file;
    long line = 1 - preambleLines;
    bool lineNamesNext = false; // without #version glslang takes 100 es
    std::size_t start = 0;
    while (start < text.size()) {
        const std::size_t end = std::min(text.find('\n', start), text.size());
        const std::string_view content = text.substr(start, end - start);
        start = end + 1;
        const std::size_t first = content.find_first_not_of(" \t\r");
        if (first != std::string_view::npos && content[first] == '#') {
            std::istringstream directive{std::string(content.substr(first + 1))};
            std::string word;
            directive >> word;
            long number = 0;
            if (word == "version" && directive >> number) {
                std::string profile;
                directive >> profile;
                lineNamesNext = (profile == "es" || number == 100) ? number >= 300 : number >= 330;
            } else if (word == "line" && directive >> number) {
                std::string source;
                std::getline(directive, source);
                source = trimmed(source);
                if (source.size() >= 2 && source.front() == '"' && source.back() == '"')
                    current = source.substr(1, source.size() - 2);
                line = number + (lineNamesNext ? 0 : 1);
                continue;
            }
            ++line;
            continue;
        }
        for (std::size_t i = 0; i < content.size();) {
            const char c = content[i];
            if (std::isspace(static_cast<unsigned char>(c))) {
                ++i;
                continue;
            }
            std::size_t j = i + 1;
            if (isIdentifierStart(c)) {
                while (j < content.size() && isIdentifierPart(content[j]))
                    ++j;
            } else if (std::isdigit(static_cast<unsigned char>(c))) {
                while (j < content.size() && (isIdentifierPart(content[j]) || content[j] == '.'))
                    ++j;
            } else if (c == '"') {
                j = std::min(content.find('"', j), content.size() - 1) + 1;
            }
            tokens.push_back({std::string(content.substr(i, j - i)), current, line});
            i = j;
        }
        ++line;
    }
    return tokens;
}

// The declarations at global scope, read far enough to know each name declared and its type as
// written (qualifiers left out, array sizes in): what glslang compares a loose uniform's with.
class GlobalScope {
  public:
    explicit GlobalScope(const std::vector<Token>& tokens) : tokens_(tokens), end_(tokens.size()) {}

    // "FILE:LINE: 'name' : ..." for the first loose uniform whose name is declared before with
    // another type; nullopt when there is none.
    std::optional<std::string> redeclaredUniform() {
        while (at_ < end_)
            if (std::optional<std::string> found = declaration()) return found;
        return std::nullopt;
    }

  private:
    struct Declared {
        std::string type;
        std::string file;
        long line = 0;
    };

    // One declaration (or what glslang will refuse), from at_ to past its end.
    std::optional<std::string> declaration() {
        bool uniform = false;
        while (at_ < end_) {
            if ((is("layout") || is("subroutine")) && nextIs("(")) {
                ++at_;
                skipGroup();
            } else if (isQualifier(tokens_[at_].text)) {
                uniform = uniform || is("uniform");
                ++at_;
            } else {
                break;
            }
        }
        if (at_ >= end_) return std::nullopt;
        if (is(";")) {
            ++at_;
            return std::nullopt;
        }
        if (is("precision")) {
            skipStatement();
            return std::nullopt;
        }
        if (is("struct")) {
            ++at_;
            std::string type = "struct";
            if (isIdentifier() && nextIs("{")) {
                type += " " + tokens_[at_].text;
                declare(tokens_[at_], type);
                ++at_;
            }
            if (is("{")) skipGroup();
            return declarators(type, uniform);
        }
        if (isIdentifier() && nextIs("{")) { // a block, whose name glslang finds as well
            const std::string type = "block " + tokens_[at_].text;
            declare(tokens_[at_], type);
            ++at_;
            const std::size_t open = at_;
            skipGroup();
            if (!is(";")) return declarators(type, false);
            ++at_;
            members(open + 1, at_ - 2); // an anonymous block's members are global names
            return std::nullopt;
        }
        if (!isIdentifier()) {
            skipStatement();
            return std::nullopt;
        }
        std::string type = tokens_[at_++].text;
        while (is("["))
            type += skipGroup();
        if (isIdentifier() && nextIs("(")) { // a function
            ++at_;
            skipGroup();
            if (is("{"))
                skipGroup();
            else
                skipStatement();
            return std::nullopt;
        }
        return declarators(type, uniform);
    }

    // `name [sizes] [= initializer], ... ;`
    std::optional<std::string> declarators(const std::string& type, bool uniform) {
        // glslang's grammar lets the first declarator be empty: `uniform float, x;` declares x.
        while (is(","))
            ++at_;
        while (isIdentifier()) {
            const Token& name = tokens_[at_++];
            std::string declared = type;
            while (is("["))
                declared += skipGroup();
            if (uniform)
                if (auto it = names_.find(name.text);
                    it != names_.end() && it->second.type != declared)
                    return name.file + ":" + std::to_string(name.line) + ": '" + name.text +
                           "' : redeclared with another type (declared at " + it->second.file +
                           ":" + std::to_string(it->second.line) + ")";
            declare(name, declared);
            if (is("="))
                while (at_ < end_ && !is(",") && !is(";"))
                    isOpening() ? void(skipGroup()) : void(++at_);
            if (!is(",")) break;
            ++at_;
        }
        skipStatement();
        return std::nullopt;
    }

    // The member declarations between first and last (indices), as global names; a block in
    // a block (which glslang refuses) is not read into.
    void members(std::size_t first, std::size_t last) {
        if (inMembers_) return;
        inMembers_ = true;
        const std::size_t after = at_, end = end_;
        at_ = first;
        end_ = std::max(first, last);
        while (at_ < end_)
            declaration();
        at_ = after;
        end_ = end;
        inMembers_ = false;
    }

    void declare(const Token& name, const std::string& type) {
        names_.emplace(name.text, Declared{type, name.file, name.line});
    }

    // A bracketed group from its opening token to past its closing one; its text.
    std::string skipGroup() {
        std::string text;
        int depth = 0;
        do {
            const std::string& token = tokens_[at_].text;
            if (token == "(" || token == "[" || token == "{") ++depth;
            if (token == ")" || token == "]" || token == "}") --depth;
            text += token;
            ++at_;
        } while (at_ < end_ && depth > 0);
        return text;
    }

    // To past the next ';' outside brackets.
    void skipStatement() {
        while (at_ < end_) {
            if (isOpening()) {
                skipGroup();
            } else if (is(";")) {
                ++at_;
                return;
            } else {
                ++at_;
            }
        }
    }

    static bool isQualifier(const std::string& word) {
        static constexpr std::string_view kQualifiers =
            " const uniform in out inout attribute varying buffer shared centroid flat smooth"
            " noperspective patch sample invariant precise highp mediump lowp coherent volatile"
            " restrict readonly writeonly nonuniformEXT devicecoherent queuefamilycoherent"
            " workgroupcoherent subgroupcoherent nonprivate subroutine ";
        return kQualifiers.find(" " + word + " ") != std::string_view::npos;
    }

    bool is(std::string_view text) const { return at_ < end_ && tokens_[at_].text == text; }
    bool nextIs(std::string_view text) const {
        return at_ + 1 < end_ && tokens_[at_ + 1].text == text;
    }
    bool isIdentifier() const { return at_ < end_ && isIdentifierStart(tokens_[at_].text[0]); }
    bool isOpening() const { return is("(") || is("[") || is("{"); }

    const std::vector<Token>& tokens_;
    std::size_t at_ = 0, end_;
    bool inMembers_ = false;
    std::map<std::string, Declared> names_;
};

// What glslang keeps pointers to (the arrays of one string each) until it has parsed a stage.
struct StageInput {
    std::string name;
    const char* namePointer = nullptr;
    const char* text = nullptr;
    int length = 0;
};

// A shader of the stage over `input`, with the environment every compile has.
std::unique_ptr<glslang::TShader> newShader(GlslStage stage, StageInput& input) {
    const EShLanguage language = languageOf(stage);
    auto shader = std::make_unique<glslang::TShader>(language);
    shader->setStringsWithLengthsAndNames(&input.text, &input.length, &input.namePointer, 1);
    shader->setPreamble(kPreamble);
    shader->setEnvInput(glslang::EShSourceGlsl, language, glslang::EShClientVulkan, 100);
    shader->setEnvClient(glslang::EShClientVulkan, glslang::EShTargetVulkan_1_3);
    shader->setEnvTarget(glslang::EShTargetSpv, glslang::EShTargetSpv_1_6);
    shader->setEnvInputVulkanRulesRelaxed();
    shader->setAutoMapBindings(true);
    shader->setAutoMapLocations(true);
    return shader;
}

// The guard above for one stage: its preprocessed text scanned. What the preprocessor refuses
// the parse reports; the text up to there is scanned all the same.
std::optional<std::string> redeclaredUniform(const GlslSource& source, StageInput& input,
                                             Includer& includer) {
    auto shader = newShader(source.stage, input);
    std::string text;
    shader->preprocess(GetDefaultResources(), kDefaultVersion, ENoProfile, false, false, kMessages,
                       &text, includer);
    const long preambleLines =
        long(std::count(kPreamble, kPreamble + std::strlen(kPreamble), '\n'));
    return GlobalScope(preprocessedTokens(text, input.name, preambleLines)).redeclaredUniform();
}

// The log of a stage that failed, parsed again in glslang's cascading mode, which reports every
// error rather than the first. It runs in a child process (fork) that writes the log down a pipe
// and ends: a crash or a hang of glslang there costs the learner the extra messages, nothing
// else. None when the child does not end well within kEveryErrorMilliseconds.
std::optional<std::string> everyErrorLog(GlslStage stage, StageInput& input, Includer& includer) {
    int fds[2];
    if (::pipe2(fds, O_CLOEXEC) != 0) return std::nullopt;
    const pid_t child = ::fork();
    if (child < 0) {
        ::close(fds[0]);
        ::close(fds[1]);
        return std::nullopt;
    }
    if (child == 0) {
        ::close(fds[0]);
        const rlimit noCore{0, 0}; // a crash here is expected now and then: no core file
        ::setrlimit(RLIMIT_CORE, &noCore);
        auto shader = newShader(stage, input);
        shader->parse(GetDefaultResources(), kDefaultVersion, false,
                      EShMessages(kMessages | EShMsgCascadingErrors), includer);
        const std::string log = shader->getInfoLog();
        for (std::size_t done = 0; done < log.size();) {
            const ssize_t n = ::write(fds[1], log.data() + done, log.size() - done);
            if (n <= 0) ::_exit(1);
            done += std::size_t(n);
        }
        ::_exit(0);
    }
    ::close(fds[1]);
    std::string log;
    bool ended = false;
    const Clock::time_point deadline =
        Clock::now() + std::chrono::milliseconds(kEveryErrorMilliseconds);
    for (;;) {
        const auto left =
            std::chrono::duration_cast<std::chrono::milliseconds>(deadline - Clock::now()).count();
        pollfd in{.fd = fds[0], .events = POLLIN, .revents = 0};
        if (left <= 0 || ::poll(&in, 1, int(left)) <= 0) break;
        char buffer[4096];
        const ssize_t n = ::read(fds[0], buffer, sizeof buffer);
        if (n <= 0) {
            ended = n == 0;
            break;
        }
        log.append(buffer, std::size_t(n));
    }
    ::close(fds[0]);
    if (!ended) ::kill(child, SIGKILL);
    int status = 0;
    while (::waitpid(child, &status, 0) < 0 && errno == EINTR) {
    }
    if (!ended || !WIFEXITED(status) || WEXITSTATUS(status) != 0) return std::nullopt;
    return log;
}

void checkStages(std::span<const GlslSource> stages) {
    if (stages.empty()) throwIo("compileGlsl: no stages given");
    std::vector<std::string> problems;
    for (std::size_t i = 0; i < stages.size(); ++i) {
        const GlslSource& source = stages[i];
        for (std::size_t j = 0; j < i; ++j)
            if (stages[j].stage == source.stage)
                problems.push_back(stages[j].path.string() + ", " + source.path.string() +
                                   ": two " + toString(source.stage) +
                                   " stages; a program takes one of each");
        if (source.text.size() > kMaxSourceBytes)
            problems.push_back(source.path.string() + ": " + std::to_string(source.text.size()) +
                               " bytes is too large for a shader");
        else if (trimmed(source.text).empty())
            problems.push_back(source.path.string() + ": empty file, no GLSL source");
    }
    if (!problems.empty()) throwInput(joined(problems, "\n"));
}

// The validator's message (lines, each an instruction's) on one line.
std::string oneLine(const std::string& text) {
    std::vector<std::string> parts;
    std::size_t start = 0;
    while (start < text.size()) {
        const std::size_t end = std::min(text.find('\n', start), text.size());
        std::string part = trimmed(std::string_view(text).substr(start, end - start));
        if (!part.empty()) parts.push_back(std::move(part));
        start = end + 1;
    }
    return joined(parts, "; ");
}

double millisecondsSince(Clock::time_point start) {
    return std::chrono::duration<double, std::milli>(Clock::now() - start).count();
}

} // namespace

std::string toString(GlslStage stage) {
    switch (stage) {
    case GlslStage::Vertex:
        return "vertex";
    case GlslStage::Fragment:
        return "fragment";
    case GlslStage::Compute:
        return "compute";
    }
    return "unknown";
}

GlslStage stageOf(const fs::path& file) {
    std::string extension = file.extension().string();
    std::transform(extension.begin(), extension.end(), extension.begin(),
                   [](unsigned char c) { return char(std::tolower(c)); });
    if (extension == ".vert" || extension == ".vs") return GlslStage::Vertex;
    if (extension == ".frag" || extension == ".fs") return GlslStage::Fragment;
    if (extension == ".comp") return GlslStage::Compute;
    throwInput(file.string() +
               ": not a GLSL stage's extension (.vert or .vs, .frag or .fs, .comp)");
}

GlslSource readGlsl(const fs::path& file, GlslStage stage) {
    std::error_code ec;
    if (fs::is_directory(file, ec)) throwInput(file.string() + ": is a folder, not a GLSL file");
    if (!fs::exists(file, ec)) throwInput(file.string() + ": no such GLSL file");
    std::optional<std::string> text = readText(file);
    if (!text) throwInput(file.string() + ": cannot read");
    return {.stage = stage, .path = file, .text = std::move(*text)};
}

GlslSource readGlsl(const fs::path& file) {
    return readGlsl(file, stageOf(file));
}

std::vector<GlslModule> compileGlsl(std::span<const GlslSource> stages, const GlslOptions& options,
                                    GlslTimes* times) {
    return compileGlsl(stages, options, times, nullptr);
}

std::vector<GlslModule> compileGlsl(std::span<const GlslSource> stages, const GlslOptions& options,
                                    GlslTimes* times, std::vector<std::string>* warnings) {
    checkStages(stages);
    initializeGlslang();
    const Clock::time_point start = Clock::now();

    Report report(stages);
    Includer includer(options.systemIncludes);
    std::vector<StageInput> inputs(stages.size());
    for (std::size_t i = 0; i < stages.size(); ++i) {
        inputs[i].name = stages[i].path.string();
        inputs[i].namePointer = inputs[i].name.c_str();
        inputs[i].text = stages[i].text.data();
        inputs[i].length = int(stages[i].text.size());
    }

    // Declared before the program, so destroyed after it (glslang's order).
    std::vector<std::unique_ptr<glslang::TShader>> shaders;
    for (std::size_t i = 0; i < stages.size(); ++i) {
        if (std::optional<std::string> redeclared =
                redeclaredUniform(stages[i], inputs[i], includer)) {
            report.add(true, *redeclared);
            continue;
        }
        auto shader = newShader(stages[i].stage, inputs[i]);
        const bool parsed =
            shader->parse(GetDefaultResources(), kDefaultVersion, false, kMessages, includer);
        std::vector<std::string> names = includer.names();
        names.push_back(inputs[i].name);
        const std::size_t errorsBefore = report.errorCount();
        std::optional<std::string> everyError;
        if (!parsed && options.everyError)
            everyError = everyErrorLog(stages[i].stage, inputs[i], includer);
        // glslang's own log ends its first error with "compilation terminated"; the cascading
        // one's errors are all the learner's.
        report.addLog(everyError ? *everyError : std::string(shader->getInfoLog()), names,
                      {inputs[i].name}, !parsed, !everyError);
        if (!parsed && report.errorCount() == errorsBefore)
            report.add(true, inputs[i].name + ": does not compile (glslang said no more)");
        shaders.push_back(std::move(shader));
    }
    std::vector<std::string> names = includer.names();
    for (const StageInput& input : inputs)
        names.push_back(input.name);
    if (report.failed()) report.fail();

    glslang::TProgram program;
    for (const auto& shader : shaders)
        program.addShader(shader.get());
    const bool linked = program.link(kMessages);
    const std::string linkLog = program.getInfoLog();
    report.addLog(linkLog, names, report.allFiles(), !linked);
    if (!linked && !report.failed())
        report.add(true, joined(report.allFiles(), ", ") + ": do not link (glslang said no more)");
    if (report.failed()) report.fail();

    // glslang's mapper for the relaxed rules: a uniform or block the stages share (the merged
    // gl_DefaultUniformBlock, a sampler of one name) gets one set and binding in all of them, a
    // varying one location on both sides, and the rest bindings no other stage uses.
    glslang::TIntermediate* first = program.getIntermediate(languageOf(stages.front().stage));
    glslang::TDefaultGlslIoResolver resolver(*first);
    glslang::TGlslIoMapper mapper;
    const bool mapped = program.mapIO(&resolver, &mapper);
    const std::string mapLog = program.getInfoLog();
    report.addLog(std::string_view(mapLog).substr(std::min(linkLog.size(), mapLog.size())), names,
                  report.allFiles(), !mapped);
    if (!mapped && !report.failed())
        report.add(true, joined(report.allFiles(), ", ") +
                             ": bindings and locations could not be mapped (glslang said no more)");
    if (report.failed()) report.fail();

    std::vector<GlslModule> modules;
    for (std::size_t i = 0; i < stages.size(); ++i) {
        GlslModule module{.stage = stages[i].stage};
        spv::SpvBuildLogger logger;
        glslang::GlslangToSpv(*program.getIntermediate(languageOf(stages[i].stage)), module.words,
                              &logger);
        report.addSpirvLog(logger.getAllMessages(), inputs[i].name);
        modules.push_back(std::move(module));
    }
    if (report.failed()) report.fail();
    if (times) times->milliseconds = millisecondsSince(start);

    // A guard: glslang's output is meant to be valid, and what the renderer is given must be.
    const Clock::time_point validateStart = Clock::now();
    for (std::size_t i = 0; i < modules.size(); ++i)
        if (std::string message = validate(modules[i].words); !message.empty())
            throwInput(inputs[i].name +
                       ": glslang generated SPIR-V that spirv-val rejects: " + oneLine(message));
    if (times) times->validateMilliseconds = millisecondsSince(validateStart);
    if (warnings) *warnings = report.warnings();
    return modules;
}

} // namespace halfway::shader
