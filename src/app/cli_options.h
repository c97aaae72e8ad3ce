// The render options shared by render, compare, gallery and window: their registration on a
// CLI11 subcommand and their application to a scene (command line over scene over defaults).
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "render/file_shading.h"
#include "scene/scene.h"
#include "vk/context.h"

namespace halfway::app {

struct RenderOptions {
    std::optional<int> width, height;
    std::optional<scene::SpecularModel> specular;
    std::optional<scene::Attenuation> attenuation;
    std::optional<scene::GammaMode> gamma;
    std::optional<scene::Transfer> transfer;
    std::optional<scene::TextureDecode> textureDecode;
    std::optional<scene::Intermediate> intermediate;
    std::optional<scene::View> view;
    std::optional<scene::ShaderKind> shader;
    std::optional<scene::MapDecode> mapDecode;
    std::optional<scene::Maps> maps;
    std::optional<double> shininess, gammaValue;
    std::string device;
    bool verbose = false;
    // A learner's shader (addShaderOptions): the files, and how long a frame may take.
    std::optional<std::string> fragment, vertex;
    double timeout = kDefaultTimeout;
    static constexpr double kDefaultTimeout = 5; // seconds
};

void addRenderOptions(CLI::App& command, RenderOptions& options);
// --fragment, --vertex and --timeout: for the commands that draw a learner's shader.
void addShaderOptions(CLI::App& command, RenderOptions& options);
// --timeout alone (`exercise check`, whose files are its arguments).
void addTimeoutOption(CLI::App& command, double& timeout);

// `--NAME VALUE` for an enumerated setting (scene/settings.h): the help lists the table's names,
// an unknown value is a usage error that lists them too.
template <typename E>
CLI::Option* addSetting(CLI::App& command, std::optional<E>& target, const std::string& help) {
    const std::string names = scene::names<E>(", ");
    return command
        .add_option_function<std::string>(
            "--" + std::string(scene::setting<E>().name),
            [&target](const std::string& value) { target = scene::parse<E>(value); },
            help + ": " + scene::names<E>("|"))
        ->check(CLI::Validator(
            [names](std::string& value) -> std::string {
                if (scene::parse<E>(value)) return {};
                return "unknown value \"" + value + "\" (expected " + names + ")";
            },
            "", "setting"));
}

// The scene with the command line's overrides applied, and the output settings in force.
struct Prepared {
    scene::Scene scene;
    scene::ResolvedOutput output;
    int width = 1280, height = 720;
    scene::ShaderKind shader = scene::ShaderKind::Specialized;
    // The learner's shading, compiled and checked, when --fragment or --vertex is given.
    std::shared_ptr<const render::ForwardShading> file;
    render::ShaderFiles files;
};
// The library a learner's shader is compiled with: halfway.glsl's folder, learner.vert.
render::ShaderLibrary shaderLibrary();
// The learner's files of `options` compiled (--verbose: the compile times on stderr).
std::shared_ptr<const render::ForwardShading> loadFileShading(const render::ShaderFiles& files,
                                                              bool verbose);
Prepared prepare(const std::string& sceneFile, const RenderOptions& options);

// An image size a command will render at, checked against the device's maxImageDimension2D;
// `what` starts the message ("--width: 9000").
struct SizeCheck {
    std::string what;
    int pixels;
};

// The one way a subcommand opens its device: validation from HALFWAY_VALIDATION=1, the first
// device whose name contains `deviceName`, and each size checked against the device's limit.
// `extra` carries what a window adds (surface extensions, the swapchain).
vk::Context openDevice(const std::string& deviceName, const std::vector<SizeCheck>& sizes,
                       vk::ContextOptions extra = {});
// The same for the render options' --device, --width and --height.
vk::Context openDevice(const RenderOptions& options, const Prepared& prepared,
                       vk::ContextOptions extra = {});

bool validationRequested();
// Exit code after a command that rendered: 1 when the validation layer said anything.
int validationExit(const vk::Context& context);

} // namespace halfway::app
