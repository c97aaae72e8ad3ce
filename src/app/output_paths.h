// The files a command reads and writes, checked before any device work: no output may be one
// of the command's inputs or another of its outputs, an image output's name ends in its
// format's extension, and an output folder is not a file. Every failure is a usage error
// (exit 2) and nothing has been written.
#pragma once

#include <filesystem>
#include <initializer_list>
#include <string>
#include <string_view>
#include <vector>

#include "scene/scene.h"

namespace halfway::app {

// A file with what it is to the user: "--png", "the scene file", "a texture of s.json".
struct NamedFile {
    std::string role;
    std::filesystem::path path;
};

// The scene file and every texture file the scene references.
std::vector<NamedFile> sceneInputs(const scene::Scene& scene);

// Refuses an output that is, through symlinks, `..` or a hard link, one of the inputs or
// another output; the message names both files.
void checkOutputs(const std::vector<NamedFile>& inputs, const std::vector<NamedFile>& outputs);

// Whether the file name ends in `extension` (".png"), in any case.
bool hasExtension(const std::filesystem::path& file, std::string_view extension);

// Refuses a file name that does not end in one of `extensions` (".png"; any case).
void checkExtension(std::string_view option, const std::filesystem::path& file,
                    std::initializer_list<std::string_view> extensions);

// Refuses an output folder that exists as something other than a folder.
void checkOutputFolder(std::string_view option, const std::filesystem::path& folder);

} // namespace halfway::app
