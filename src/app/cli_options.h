// The render options shared by render, compare, gallery and window: their registration on a
// CLI11 subcommand and their application to a scene (command line over scene over defaults).
#pragma once

#include <optional>
#include <string>

#include <CLI/CLI.hpp>

#include "scene/scene.h"
#include "vk/context.h"

namespace halfway::app {

struct RenderOptions {
    std::optional<int> width, height;
    std::string specular, attenuation, gamma, transfer, textureDecode, intermediate, shader;
    std::optional<double> shininess, gammaValue;
    std::string device;
    bool verbose = false;
};

void addRenderOptions(CLI::App& command, RenderOptions& options);

// The scene with the command line's overrides applied, and the output settings in force.
struct Prepared {
    scene::Scene scene;
    scene::ResolvedOutput output;
    int width = 1280, height = 720;
    bool uber = false; // --shader uber
};
Prepared prepare(const std::string& sceneFile, const RenderOptions& options);

// The device context of a subcommand that renders: validation from HALFWAY_VALIDATION=1,
// and the image size checked against the device's limit. `extra` carries what a window adds
// (surface extensions, the swapchain); its device name and validation are set here.
vk::Context openDevice(const RenderOptions& options, const Prepared& prepared,
                       vk::ContextOptions extra = {});

bool validationRequested();
// Exit code after a command that rendered: 1 when the validation layer said anything.
int validationExit(const vk::Context& context);

} // namespace halfway::app
