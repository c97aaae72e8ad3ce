// Output paths against input paths: resolved the way the kernel would open them.
#include "app/output_paths.h"

#include <algorithm>
#include <cctype>
#include <system_error>

#include "base/error.h"

namespace halfway::app {
namespace {

namespace fs = std::filesystem;

// Where a path leads: absolute, every symlink followed (a dangling one too, to where it points),
// `.` and `..` gone. A path that cannot be resolved further stays as it was made absolute.
fs::path resolve(const fs::path& file) {
    std::error_code ec;
    fs::path p = fs::absolute(file, ec);
    if (ec) return file.lexically_normal();
    for (int hops = 0; hops < 40 && fs::is_symlink(p, ec); ++hops) {
        const fs::path target = fs::read_symlink(p, ec);
        if (ec) break;
        p = target.is_absolute() ? target : p.parent_path() / target;
    }
    fs::path resolved = fs::weakly_canonical(p, ec);
    return ec ? p.lexically_normal() : resolved;
}

// Whether writing `a` would replace `b`'s contents: the same existing file (hard links
// included), or the same place once resolved.
bool sameFile(const fs::path& a, const fs::path& b) {
    std::error_code ec;
    if (fs::equivalent(a, b, ec) && !ec) return true;
    return resolve(a) == resolve(b);
}

} // namespace

std::vector<NamedFile> sceneInputs(const scene::Scene& scene) {
    std::vector<NamedFile> inputs;
    for (const fs::path& file : scene::inputFiles(scene))
        inputs.push_back({file == scene.file ? std::string("the scene file")
                                             : "a texture of " + scene.file.filename().string(),
                          file});
    return inputs;
}

void checkOutputs(const std::vector<NamedFile>& inputs, const std::vector<NamedFile>& outputs) {
    for (std::size_t i = 0; i < outputs.size(); ++i) {
        const NamedFile& out = outputs[i];
        // An output is written to a temporary file and renamed over the old one, which would
        // replace a device, a pipe or a folder with a plain file.
        std::error_code ec;
        const fs::file_status status = fs::status(out.path, ec);
        if (fs::exists(status) && !fs::is_regular_file(status))
            throwInput(out.role + " " + out.path.string() +
                       ": not a regular file (a folder, device or pipe); give a file name");
        for (const NamedFile& in : inputs)
            if (sameFile(out.path, in.path))
                throwInput(out.role + " " + out.path.string() + " is " + in.role + " (" +
                           in.path.string() + "): an output may not overwrite an input");
        for (std::size_t j = 0; j < i; ++j)
            if (sameFile(out.path, outputs[j].path))
                throwInput(out.role + " " + out.path.string() + " and " + outputs[j].role + " " +
                           outputs[j].path.string() +
                           " are the same file: each output needs a file of its own");
    }
}

bool hasExtension(const fs::path& file, std::string_view extension) {
    const std::string ext = file.extension().string();
    return std::equal(
        ext.begin(), ext.end(), extension.begin(), extension.end(),
        [](unsigned char a, unsigned char b) { return std::tolower(a) == std::tolower(b); });
}

void checkExtension(std::string_view option, const fs::path& file,
                    std::initializer_list<std::string_view> extensions) {
    std::string expected;
    for (std::string_view e : extensions) {
        if (hasExtension(file, e)) return;
        expected += (expected.empty() ? "" : " or ") + std::string(e);
    }
    throwInput(std::string(option) + " " + file.string() + ": the file name must end in " +
               expected + ", the format " + std::string(option) + " writes");
}

void checkOutputFolder(std::string_view option, const fs::path& folder) {
    std::error_code ec;
    const fs::file_status status = fs::status(folder, ec);
    if (fs::exists(status) && !fs::is_directory(status))
        throwInput(std::string(option) + " " + folder.string() + ": is a file, not a folder");
}

} // namespace halfway::app
