// GLSL compiled at run time, in-process, by glslang: a learner's shader stages linked as one
// program and turned into Vulkan SPIR-V with glslang's relaxed Vulkan rules, so that
// LearnOpenGL's `#version 330 core` files (loose uniforms, no layout qualifiers) compile as they
// are. halfway's own shaders are compiled at build time; nothing here runs for them.
#pragma once

#include <filesystem>
#include <span>
#include <string>
#include <vector>

#include "shader/spirv.h"

namespace halfway::shader {

enum class GlslStage { Vertex, Fragment, Compute };

// "vertex", "fragment", "compute".
std::string toString(GlslStage stage);

// The stage a file's extension names: .vert and .vs (LearnOpenGL's), .frag and .fs, .comp.
// Throws Error(BadInput) naming the file for any other extension.
GlslStage stageOf(const std::filesystem::path& file);

// One stage's source: `path` names it in messages and is where `#include "..."` starts.
struct GlslSource {
    GlslStage stage = GlslStage::Fragment;
    std::filesystem::path path;
    std::string text;
};

struct GlslOptions {
    // Where `#include <name>` looks (halfway.glsl's folder); `#include "name"` looks beside the
    // including file first, then here.
    std::vector<std::filesystem::path> systemIncludes;
    // A stage that fails is parsed again for the rest of its errors (glslang stops at the first),
    // in a child process: see glsl.cpp's everyErrorLog.
    bool everyError = true;
};

// One compiled stage.
struct GlslModule {
    GlslStage stage = GlslStage::Fragment;
    Words words;
};

// What a compile took, for --verbose: glslang's parse, link and SPIR-V generation, and apart
// from it the check of the generated modules with spirv-val.
struct GlslTimes {
    double milliseconds = 0;
    double validateMilliseconds = 0;
};

// Compiles the stages (at most one of each) as one program: one glslang TProgram, so that the
// loose uniforms of all stages become one merged `gl_DefaultUniformBlock` at one set and
// binding, and the stages can share one pipeline layout. Relaxed Vulkan rules, bindings and
// locations mapped automatically, glslang's default resource limits, Vulkan 1.3 and SPIR-V 1.6
// targets. `#include` works without the learner enabling GL_GOOGLE_include_directive.
//
// Throws Error(BadInput) whose message holds every error and warning glslang reported, one per
// line, as "FILE:LINE: message" (FILE the file the message is about, included files by their
// path; no line: "FILE: message"), errors first. glslang ends each stage at its first error (what
// it says about its own early end is left out), so a stage reports at most one error at a line,
// and the link runs only when every stage compiled. A loose uniform redeclared with another type,
// which crashes glslang 12, is found before glslang parses the stage and reported in the same form.
std::vector<GlslModule> compileGlsl(std::span<const GlslSource> stages,
                                    const GlslOptions& options = {}, GlslTimes* times = nullptr);

// The same, and `warnings` receives the warnings of a compile that succeeds, one per line in the
// form of the error lines (a failed compile has them in its Error's message, after the errors).
std::vector<GlslModule> compileGlsl(std::span<const GlslSource> stages, const GlslOptions& options,
                                    GlslTimes* times, std::vector<std::string>* warnings);

// Reads `file` as the source of the stage of its extension (stageOf) or of `stage`. Throws
// Error(BadInput) naming the file when it cannot be read (or, for the first, has no stage's
// extension).
GlslSource readGlsl(const std::filesystem::path& file, GlslStage stage);
GlslSource readGlsl(const std::filesystem::path& file);

} // namespace halfway::shader
