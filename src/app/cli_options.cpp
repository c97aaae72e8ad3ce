// Render options: parsing, checking and applying them over the scene file.
#include "app/cli_options.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "base/error.h"

namespace halfway::app {

void addRenderOptions(CLI::App& command, RenderOptions& o) {
    command.add_option("--width", o.width, "Image width in pixels [1280]");
    command.add_option("--height", o.height, "Image height in pixels [720]");
    command.add_option("--specular", o.specular,
                       "Specular model of every material: phong|blinn-phong");
    command.add_option("--shininess", o.shininess, "Specular exponent of every material, >= 0");
    command.add_option("--attenuation", o.attenuation,
                       "Light fall-off: none|inverse|inverse-square");
    command.add_option("--gamma", o.gamma, "Output encoding: off|srgb|shader|compute [srgb]");
    command.add_option(
        "--transfer", o.transfer,
        "Curve of shader/compute encoding: srgb|power|srgb-sqrt|srgb-poly|srgb-near [srgb]");
    command.add_option("--gamma-value", o.gammaValue, "Exponent G of the power curve, > 0 [2.2]");
    command.add_option(
        "--texture-decode", o.textureDecode,
        "sRGB texture decode: hardware|shader|none|after-filter [hardware; none with --gamma off]");
    command.add_option("--intermediate", o.intermediate,
                       "Linear image the compute encoding reads: rgba16f|rgba32f|rgba8 [rgba16f]");
    command.add_option("--shader", o.shader,
                       "Fragment shading: specialized (a pipeline per variant) or uber (one "
                       "runtime-switched module, the baseline) [specialized]");
    command.add_option("--device", o.device,
                       "Use the first Vulkan device whose name contains NAME");
    command.add_flag("--verbose", o.verbose,
                     "Say on stderr which variants, images and passes were needed");
}

namespace {

template <typename T>
T parseChoice(const std::string& option, const std::string& value,
              std::optional<T> (*parse)(std::string_view), const char* choices) {
    auto parsed = parse(value);
    if (!parsed)
        throwInput(option + ": unknown value \"" + value + "\" (expected " + choices + ")");
    return *parsed;
}

} // namespace

Prepared prepare(const std::string& sceneFile, const RenderOptions& o) {
    // Options are checked before the scene is read, so a usage error never depends on it.
    for (auto [name, value] : {std::pair{"--width", o.width}, std::pair{"--height", o.height}})
        if (value && *value < 1)
            throwInput(std::string(name) + ": must be at least 1 (got " + std::to_string(*value) +
                       ")");
    if (o.shininess && !(std::isfinite(*o.shininess) && *o.shininess >= 0 && *o.shininess <= 1e6))
        throwInput("--shininess: must be a finite number in [0, 1e6]");
    if (o.gammaValue &&
        !(std::isfinite(*o.gammaValue) && *o.gammaValue > 0 && *o.gammaValue <= 1e6))
        throwInput("--gamma-value: must be a finite number > 0");
    scene::OutputOptions cli;
    if (!o.gamma.empty())
        cli.gamma =
            parseChoice("--gamma", o.gamma, scene::parseGammaMode, "off, srgb, shader, compute");
    if (!o.transfer.empty())
        cli.transfer = parseChoice("--transfer", o.transfer, scene::parseTransfer,
                                   "srgb, power, srgb-sqrt, srgb-poly, srgb-near");
    if (!o.textureDecode.empty())
        cli.textureDecode =
            parseChoice("--texture-decode", o.textureDecode, scene::parseTextureDecode,
                        "hardware, shader, none, after-filter");
    if (!o.intermediate.empty())
        cli.intermediate = parseChoice("--intermediate", o.intermediate, scene::parseIntermediate,
                                       "rgba16f, rgba32f, rgba8");
    cli.gammaValue = o.gammaValue;
    if (!o.shader.empty() && o.shader != "specialized" && o.shader != "uber")
        throwInput("--shader: unknown value \"" + o.shader + "\" (expected specialized, uber)");
    std::optional<scene::SpecularModel> specular;
    if (!o.specular.empty())
        specular =
            parseChoice("--specular", o.specular, scene::parseSpecularModel, "phong, blinn-phong");
    std::optional<scene::Attenuation> attenuation;
    if (!o.attenuation.empty())
        attenuation = parseChoice("--attenuation", o.attenuation, scene::parseAttenuation,
                                  "none, inverse, inverse-square");

    Prepared p{.scene = scene::loadScene(sceneFile)};
    for (auto& object : p.scene.objects) {
        if (specular) object.material.specular.model = *specular;
        if (o.shininess) object.material.specular.shininess = *o.shininess;
    }
    if (attenuation) p.scene.attenuation = *attenuation;
    p.output = scene::resolveOutput(p.scene.output, cli);
    p.width = o.width.value_or(1280);
    p.height = o.height.value_or(720);
    p.uber = o.shader == "uber";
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
    return openDevice(o.device,
                      {{"--width: " + std::to_string(p.width), p.width},
                       {"--height: " + std::to_string(p.height), p.height}},
                      std::move(extra));
}

int validationExit(const vk::Context& context) {
    int messages = context.validationMessages();
    if (messages == 0) return 0;
    std::fprintf(stderr, "halfway: the validation layer reported %d message%s\n", messages,
                 messages == 1 ? "" : "s");
    return int(ExitCode::Internal);
}

} // namespace halfway::app
