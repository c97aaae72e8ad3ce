// The forward pass drawn with a learner's shader: GLSL files compiled at run time (glslang),
// checked against the names table (render/shader_names.h) and fed by name. Its layouts, vertex
// input, per-draw uniform blocks and specialization constants all come from the modules'
// reflection; the rest of the frame (attachments, compute pass, readback) is as the settings say.
#pragma once

#include <filesystem>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "render/forward_shading.h"
#include "render/shader_names.h"
#include "shader/glsl.h"

namespace halfway::render {

// The stages a learner gives; a missing one is halfway's (shaders/learner.vert, or the
// halfway-dialect fragment `halfway.frag` beside halfway.glsl).
struct ShaderFiles {
    std::optional<std::filesystem::path> vertex, fragment;
    bool empty() const { return !vertex && !fragment; }
    // "my.frag", "my.vert + my.frag": the learner's files, for messages.
    std::string describe() const;
};

// One uniform block of the program as a frame writes it: at its binding of HW_SET_OBJECT, one
// copy per object (a dynamic offset), each member fed by its row of the names table.
struct FedMember {
    UniformId id;
    shader::NamedMember member;
};
struct FedBlock {
    std::string name;
    std::uint32_t binding = 0;
    std::uint32_t offset = 0; // within an object's copy of all blocks
    std::uint32_t size = 0;
    std::vector<FedMember> members;
};

// A specialization constant fed by name, in the stages that declare it.
struct FedConstant {
    UniformId id;
    std::uint32_t constantId = 0;
    shader::Scalar type = shader::Scalar::Other;
};

// The compiled, checked and relocated program.
struct FileProgram {
    std::string name; // the files, for messages: "blinn.frag" or "my.vert + my.frag"
    shader::Words vertex, fragment;
    shader::Words fragmentLinear; // the fragment stage also writing location 1 (--exr)
    std::vector<FedConstant> vertexConstants, fragmentConstants;
    std::vector<FedBlock> blocks;
    std::uint32_t blockStride = 0;    // one object's copy of every block, aligned
    std::set<std::uint32_t> samplers; // the HW_SET_TEXTURE bindings the stages sample
    std::vector<int> attributes;      // the attribute locations the vertex stage reads
    double glslangMs = 0;             // glslang's compile of the fragment stage
    double vertexGlslangMs = 0;       // ... and of the learner's vertex stage (0: halfway's)
};

// Where halfway.glsl, shading.h and halfway.frag are (installed: share/halfway/shaders).
struct ShaderLibrary {
    std::filesystem::path directory;
    shader::Words learnerVertex; // shaders/learner.vert, built in
};

// Compiles and checks the files. Throws Error(BadInput): compile errors as FILE:LINE lines; a
// name halfway does not know, a type or array size that does not fit, two samplers, any other
// descriptor, an output other than one vec4, a fragment input the vertex stage does not write:
// each naming the file, the declaration's line and the known names.
FileProgram compileFiles(const ShaderFiles& files, const ShaderLibrary& library);

// The shading of a compiled program.
std::shared_ptr<const ForwardShading> fileShading(FileProgram program);

} // namespace halfway::render
