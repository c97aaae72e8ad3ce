// The lecture as exercises (docs/exercises.md): each is a scene, the settings its reference is
// rendered with, the cases a learner's shader is graded on and the known wrong answers. The
// shaders are files, in LearnOpenGL's dialect: exercises/NAME/starter.fs, the learner's start,
// and exercises/NAME/ID.fs for each mistake (installed in share/halfway/exercises).
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <glm/glm.hpp>

#include "app/cli_options.h"
#include "scene/scene.h"

namespace halfway::app::exercise {

// A known wrong answer: the shader exercises/NAME/ID.fs ("starter" is the starter itself).
struct Mistake {
    std::string id;
    std::string label; // what the learner did: "encoded twice"
    std::string why;   // why it is wrong: "the framebuffer is sRGB, so the shader must not encode"
};

// One rendering the shader is graded on. The cases move the camera and the lights and change the
// exponent through the uniforms, so that a shader which hard-codes one image's answer fails.
struct Case {
    std::string name;                    // "lecture", "overhead", "grazing", "exponent-8"
    std::string what;                    // "the lecture's camera, the light 0.5 above the floor"
    std::optional<scene::Camera> camera; // none: the scene file's
    std::optional<glm::dvec3> light;     // where the first light goes (none: where it is)
    glm::dvec3 lightOffset{0};           // added to every light (after `light`)
    std::optional<double> shininess;     // none: the settings' (or the scene's)
};

struct Exercise {
    std::string name;
    std::string task;   // one line: what to do
    std::string lesson; // the lecture's point it teaches
    std::string scene;  // a seed scene's file name (the scene directory's)
    // The settings the reference is rendered with; the learner's shader draws under the same
    // ones (the framebuffer's format, the texture's), whatever it does with them.
    RenderOptions settings;
    std::vector<Case> cases;
    std::vector<Mistake> mistakes;
    // Part of the key of the mistakes' cached images: raise it when a case or a setting changes.
    int version = 1;
};

// Every exercise, in the order of the lecture.
const std::vector<Exercise>& exercises();
// The exercise named `name`; a usage error listing the names otherwise.
const Exercise& find(std::string_view name);

// dataDirectory()/exercises: the source tree's exercises/ for the build tree's binary.
std::filesystem::path directory();
std::filesystem::path starterFile(const Exercise& exercise);
std::filesystem::path mistakeFile(const Exercise& exercise, const Mistake& mistake);
// A shipped file's bytes; BadInput naming it when it cannot be read.
std::string fileText(const std::filesystem::path& file);

} // namespace halfway::app::exercise
