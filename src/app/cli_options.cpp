// Render options: parsing, checking and applying them over the scene file.
#include "app/cli_options.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "app/data_dir.h"
#include "base/error.h"
#include "vk/shader_module.h"

namespace halfway::app {

void addRenderOptions(CLI::App& command, RenderOptions& o) {
    command.add_option("--width", o.width, "Image width in pixels [1280]");
    command.add_option("--height", o.height, "Image height in pixels [720]");
    addSetting(command, o.specular, "Specular model of every material");
    command.add_option("--shininess", o.shininess, "Specular exponent of every material, >= 0");
    addSetting(command, o.attenuation, "Light fall-off");
    addSetting(command, o.gamma, "Output encoding [srgb]");
    addSetting(command, o.transfer, "Curve of the shader and compute encodings [srgb]");
    command.add_option("--gamma-value", o.gammaValue, "Exponent G of the power curve, > 0 [2.2]");
    addSetting(command, o.textureDecode, "sRGB texture decode [hardware; none with --gamma off]");
    addSetting(command, o.intermediate, "Linear image the compute encoding reads [rgba16f]");
    addSetting(command, o.view, "What the frame shows [final]");
    addSetting(command, o.mapDecode,
               "Decode of every specular and normal map [each map's encoding, linear by default]");
    addSetting(command, o.maps, "Draw the materials' specular and normal maps [on]");
    addSetting(command, o.shader,
               "Fragment shading: a pipeline per variant, or one runtime-switched module "
               "(the baseline) [specialized]");
    command.add_option("--device", o.device,
                       "Use the first Vulkan device whose name contains NAME");
    command.add_flag("--verbose", o.verbose,
                     "Say on stderr which variants, images and passes were needed");
}

void addShaderOptions(CLI::App& command, RenderOptions& o) {
    command.add_option("--fragment", o.fragment,
                       "Your fragment shader (GLSL; LearnOpenGL's dialect or halfway's), compiled "
                       "at run time, in place of halfway's (docs/your-shader.md)");
    command.add_option("--vertex", o.vertex, "Your vertex shader (GLSL), in place of halfway's");
    addTimeoutOption(command, o.timeout);
}

void addTimeoutOption(CLI::App& command, double& timeout) {
    command.add_option("--timeout", timeout,
                       "Seconds a frame may take before halfway gives up on it (exit 6) [5]");
}

render::ShaderLibrary shaderLibrary() {
    return {.directory = shaderDirectory(), .learnerVertex = vk::loadModule("learner.vert")};
}

std::shared_ptr<const render::ForwardShading> loadFileShading(const render::ShaderFiles& files,
                                                              bool verbose) {
    const auto start = std::chrono::steady_clock::now();
    render::FileProgram program = render::compileFiles(files, shaderLibrary());
    const double total =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    if (verbose) {
        if (files.vertex)
            std::fprintf(stderr, "halfway: %s: glslang %.1f ms\n", files.vertex->c_str(),
                         program.vertexGlslangMs);
        std::fprintf(stderr, "halfway: %s: glslang %.1f ms\n",
                     files.fragment ? files.fragment->c_str() : "halfway.frag", program.glslangMs);
        std::fprintf(stderr, "halfway: %s: %.1f ms in all (compiles, names check, relocation)\n",
                     program.name.c_str(), total);
    }
    return render::fileShading(std::move(program));
}

Prepared prepare(const std::string& sceneFile, const RenderOptions& o) {
    // Options are checked before the scene is read, so a usage error never depends on it.
    for (auto [name, value] : {std::pair{"--width", o.width}, std::pair{"--height", o.height}})
        if (value && *value < 1)
            throwInput(std::string(name) + ": must be at least 1 (got " + std::to_string(*value) +
                       ")");
    if (o.shininess && !(std::isfinite(*o.shininess) && *o.shininess >= 0 && *o.shininess <= 1e6))
        throwInput("--shininess: must be a finite number in [0, 1e6]");
    if (!(std::isfinite(o.timeout) && o.timeout > 0))
        throwInput("--timeout: must be a number of seconds > 0");
    if (o.gammaValue &&
        !(std::isfinite(*o.gammaValue) && *o.gammaValue > 0 && *o.gammaValue <= 1e6))
        throwInput("--gamma-value: must be a finite number > 0");
    const scene::OutputOptions cli{.gamma = o.gamma,
                                   .transfer = o.transfer,
                                   .gammaValue = o.gammaValue,
                                   .textureDecode = o.textureDecode,
                                   .intermediate = o.intermediate,
                                   .view = o.view,
                                   .mapDecode = o.mapDecode,
                                   .maps = o.maps};
    Prepared p{.scene = scene::loadScene(sceneFile)};
    for (auto& object : p.scene.objects) {
        if (o.specular) object.material.specular.model = *o.specular;
        if (o.shininess) object.material.specular.shininess = *o.shininess;
    }
    if (o.attenuation) p.scene.attenuation = *o.attenuation;
    p.output = scene::resolveOutput(p.scene.output, cli);
    p.width = o.width.value_or(1280);
    p.height = o.height.value_or(720);
    p.shader = o.shader.value_or(scene::ShaderKind::Specialized);
    if (p.shader == scene::ShaderKind::Uber && p.output.view != scene::View::Final)
        throwInput("--view " + std::string(scene::name(p.output.view)) +
                   ": --shader uber draws the final view only (use --shader specialized)");
    if (p.shader == scene::ShaderKind::Uber && p.output.maps == scene::Maps::On)
        for (std::size_t k = 0; k < p.scene.objects.size(); ++k)
            if (const auto& m = p.scene.objects[k].material; m.normalMap || m.specularMap)
                throwInput("objects[" + std::to_string(k) +
                           "].material: --shader uber draws no specular or normal maps (use "
                           "--maps off or --shader specialized)");
    if (o.fragment) p.files.fragment = *o.fragment;
    if (o.vertex) p.files.vertex = *o.vertex;
    if (!p.files.empty()) {
        if (o.shader)
            throwInput("--shader: a shader of your own (--fragment, --vertex) replaces halfway's");
        if (p.output.view != scene::View::Final)
            throwInput("--view " + std::string(scene::name(p.output.view)) +
                       ": your shader draws what it draws; --view is for halfway's own");
        p.file = loadFileShading(p.files, o.verbose);
    }
    return p;
}

bool validationRequested() {
    const char* value = std::getenv("HALFWAY_VALIDATION");
    return value && std::string(value) == "1";
}

vk::Context openDevice(const std::string& deviceName, const std::vector<SizeCheck>& sizes,
                       vk::ContextOptions extra) {
    extra.deviceName = deviceName;
    extra.validation = validationRequested();
    vk::Context context = vk::createContext(extra);
    const std::uint32_t limit = context.properties.limits.maxImageDimension2D;
    for (const SizeCheck& size : sizes)
        if (std::uint32_t(size.pixels) > limit)
            throwInput(size.what + " exceeds the device's maxImageDimension2D (" +
                       std::to_string(limit) + ")");
    return context;
}

vk::Context openDevice(const RenderOptions& o, const Prepared& p, vk::ContextOptions extra) {
    vk::Context context = openDevice(o.device,
                                     {{"--width: " + std::to_string(p.width), p.width},
                                      {"--height: " + std::to_string(p.height), p.height}},
                                     std::move(extra));
    // Only a learner's shader may never end; halfway's own frames are waited for.
    if (p.file) {
        context.frameTimeoutSeconds = o.timeout;
        context.frameTimeoutCause = "the shader " + p.files.describe();
    }
    return context;
}

int validationExit(const vk::Context& context) {
    int messages = context.validationMessages();
    if (messages == 0) return 0;
    std::fprintf(stderr, "halfway: the validation layer reported %d message%s\n", messages,
                 messages == 1 ? "" : "s");
    return int(ExitCode::Internal);
}

} // namespace halfway::app
