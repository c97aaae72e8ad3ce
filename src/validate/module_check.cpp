// Checking one module against the validator and halfway's slot table, and finding the modules
// a list of paths names.
#include "validate/module_check.h"

#include <algorithm>

#include "base/error.h"
#include "base/text.h"
#include "render/shader_names.h"

namespace halfway::validate {
namespace {

namespace fs = std::filesystem;

// `words`: the module's words when they are already in memory (a built-in module), else it is
// read from `path`.
ModuleReport check(ModuleReport m, const shader::Words* words, InterfaceCheck interface) {
    m.slotName =
        m.fileName.ends_with(".spv") ? m.fileName.substr(0, m.fileName.size() - 4) : m.fileName;
    if (interface == InterfaceCheck::Halfway) m.slot = render::findSlot(m.slotName);
    try {
        m.words = words ? *words : shader::readSpirv(m.path);
        // What SPIRV-Tools does not know is named, not called invalid; the validator runs
        // when its parser knows every instruction, the interface is read from what it knows.
        shader::KnownPart known = shader::knownPart(m.words);
        m.unknown = known.unknown;
        if (!known.stripped) {
            std::string invalid = shader::validate(m.words);
            if (!invalid.empty()) {
                m.problems.push_back("invalid SPIR-V: " + invalid);
                return m;
            }
        }
        try {
            m.interface = shader::reflect(known.words, m.fileName);
        } catch (const Error&) {
            // What is left of a module without the parts SPIRV-Tools does not know need not be
            // a valid module, which reflection requires: the module stays "not checked", with
            // its interface unread.
            if (!known.stripped) throw;
            return m;
        }
        if (m.slot) {
            auto problems = render::compareInterface(*m.slot, *m.interface);
            if (!problems.empty())
                m.problems.push_back("interface differs from halfway's " + m.slotName + ": " +
                                     joined(problems));
        }
    } catch (const Error& e) {
        // readSpirv's and reflect's messages already start with the file.
        std::string message = e.what();
        std::string prefix = m.path.string() + ": ";
        m.problems.push_back(message.starts_with(prefix) ? message.substr(prefix.size()) : message);
    }
    return m;
}

} // namespace

ModuleReport checkModule(const fs::path& file, InterfaceCheck interface) {
    return check({.path = file, .fileName = file.filename().string()}, nullptr, interface);
}

bool isGlsl(const fs::path& file) {
    const std::string ext = file.extension().string();
    return ext == ".vert" || ext == ".vs" || ext == ".frag" || ext == ".fs" || ext == ".comp";
}

ModuleReport checkGlsl(const fs::path& file, shader::GlslStage stage,
                       const std::vector<fs::path>& includes) {
    ModuleReport m{.path = file, .glsl = true, .fileName = file.filename().string()};
    std::string source;
    shader::Words words;
    try {
        const shader::GlslSource glsl = shader::readGlsl(file, stage);
        source = glsl.text;
        words = std::move(
            shader::compileGlsl(std::span(&glsl, 1), {.systemIncludes = includes}).front().words);
    } catch (const Error& e) {
        // Every error glslang reported, each "FILE:LINE: message".
        const std::string text = e.what();
        for (std::size_t at = 0; at < text.size();) {
            const std::size_t end = std::min(text.find('\n', at), text.size());
            m.problems.push_back(text.substr(at, end - at));
            at = end + 1;
        }
        return m;
    }
    m = check(std::move(m), &words, InterfaceCheck::None);
    for (std::string& problem : m.problems) // check()'s messages do not name the file
        problem = file.string() + ": " + problem;
    if (m.problems.empty() && stage != shader::GlslStage::Compute)
        for (std::string& problem : render::checkNames(m.words, file.string(), source))
            m.problems.push_back(std::move(problem));
    return m;
}

ModuleReport checkBuiltin(const std::string& name, const shader::Words& words,
                          InterfaceCheck interface) {
    return check({.path = "built-in " + name + ".spv", .builtin = true, .fileName = name + ".spv"},
                 &words, interface);
}

std::vector<fs::path> modulesIn(const fs::path& folder, bool subfolders) {
    std::vector<fs::path> files;
    std::error_code ec;
    // Symbolic links to folders are not followed, so a link back up cannot loop.
    for (fs::recursive_directory_iterator it(folder, ec), end; !ec && it != end; it.increment(ec)) {
        if (!subfolders) it.disable_recursion_pending();
        if (it->path().extension() == ".spv" && !it->is_directory()) files.push_back(it->path());
    }
    if (ec) throwInput(folder.string() + ": cannot list the folder (" + ec.message() + ")");
    if (files.empty()) throwInput(folder.string() + ": folder holds no .spv modules");
    std::sort(files.begin(), files.end());
    return files;
}

std::vector<fs::path> inputs(const std::vector<std::string>& paths) {
    std::vector<fs::path> files;
    for (const fs::path p : paths) {
        std::error_code ec;
        if (fs::is_directory(p, ec)) {
            auto inFolder = modulesIn(p);
            files.insert(files.end(), inFolder.begin(), inFolder.end());
        } else {
            files.push_back(p); // readSpirv names what is wrong with it
        }
    }
    return files;
}

} // namespace halfway::validate
