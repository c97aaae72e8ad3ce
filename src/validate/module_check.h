// One SPIR-V module checked as `halfway validate` checks it: read, spirv-val for Vulkan 1.3,
// reflected, and compared with halfway's slot of its name when asked; and the files a list of
// paths names.
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "render/pipeline_interface.h"
#include "shader/glsl.h"
#include "shader/reflect.h"
#include "shader/spirv.h"

namespace halfway::validate {

// A module is OK, not checked (it uses what the linked SPIRV-Tools does not know, so the
// validator's verdict says nothing), or invalid.
enum class Status { Ok, NotChecked, Invalid };

// Whether a module's interface is compared with halfway's slot of its name ("forward.frag" for
// forward.frag.spv). A file of another project may share a name with one of halfway's modules
// and expect nothing of halfway's layouts, so only halfway's own modules are compared unless
// the user asks.
enum class InterfaceCheck { Halfway, None };

struct ModuleReport {
    std::filesystem::path path; // as given, or "built-in NAME.spv"
    bool builtin = false;       // built into halfway
    bool glsl = false;          // compiled from GLSL: each problem is a line that names the file
    std::string fileName;       // NAME.spv
    std::string slotName;       // the file name without ".spv"
    const render::ModuleSlot* slot = nullptr; // compared with it; nullptr: validated on its own
    shader::Words words;                      // empty when unreadable
    std::vector<std::string> problems;
    std::vector<std::string> unknown;           // to SPIRV-Tools: "capability 4473", ...
    std::optional<shader::Interface> interface; // of the part SPIRV-Tools knows
    Status status() const {
        return !problems.empty()  ? Status::Invalid
               : !unknown.empty() ? Status::NotChecked
                                  : Status::Ok;
    }
    bool ok() const { return status() == Status::Ok; }
};

// Read, spirv-val, reflect, compare: the first failing step's message is the problem.
ModuleReport checkModule(const std::filesystem::path& file, InterfaceCheck check);
// A GLSL file (a learner's shader) compiled in-process as `stage` (glslang, `includes` for
// `#include <...>`), then checked as a module is, and a vertex or fragment stage against the
// names halfway feeds (render/shader_names.h). Compile errors are its problems, one a line.
ModuleReport checkGlsl(const std::filesystem::path& file, shader::GlslStage stage,
                       const std::vector<std::filesystem::path>& includes);
// Whether a file's extension is one of GLSL's (.vert .vs .frag .fs .comp).
bool isGlsl(const std::filesystem::path& file);

// halfway's built-in module `name` ("forward.frag"), reported as "built-in forward.frag.spv".
ModuleReport checkBuiltin(const std::string& name, const shader::Words& words,
                          InterfaceCheck check);

// The .spv files in a folder, and in its subfolders when `subfolders` (another project's tree),
// sorted by path; a folder without any is bad input.
std::vector<std::filesystem::path> modulesIn(const std::filesystem::path& folder,
                                             bool subfolders = true);

// The files named, folders expanded by modulesIn; anything else is kept for checkModule to
// name what is wrong with it.
std::vector<std::filesystem::path> inputs(const std::vector<std::string>& paths);

} // namespace halfway::validate
