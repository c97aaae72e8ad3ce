// `halfway probe`: what one pixel sees and why, from the reference (reference/probe.h), beside
// what the device drew there.
#include <array>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <limits>
#include <memory>
#include <optional>
#include <string>

#include <nlohmann/json.hpp>

#include "app/cli_options.h"
#include "app/commands.h"
#include "app/probe_report.h"
#include "base/error.h"
#include "reference/probe.h"
#include "render/renderer.h"

namespace halfway::app {
namespace {

struct ProbeArgs {
    std::string scene;
    RenderOptions options;
    std::string pixel; // X,Y
    bool json = false;
};

} // namespace

// "X,Y": two integers (a sign allowed, so that -1,0 is refused as outside, not as malformed).
Pixel parsePixel(const std::string& text, const std::string& option) {
    auto number = [&](const char* first, const char* last, long long& value) {
        auto [end, ec] = std::from_chars(first, last, value);
        if (ec == std::errc::result_out_of_range) {
            value = first[0] == '-' ? -1 : std::numeric_limits<long long>::max();
            return true;
        }
        return ec == std::errc() && end == last;
    };
    const std::size_t comma = text.find(',');
    Pixel p;
    const char* begin = text.data();
    const char* end = begin + text.size();
    if (comma == std::string::npos || !number(begin, begin + comma, p.x) ||
        !number(begin + comma + 1, end, p.y))
        throwInput(option + ": expected X,Y (two integers, e.g. 640,360), got \"" + text + "\"");
    return p;
}

void checkPixel(const Pixel& pixel, const std::string& option, const std::string& text, int width,
                int height) {
    if (pixel.x < 0 || pixel.y < 0 || pixel.x >= width || pixel.y >= height)
        throwInput(option + ": " + text + " is outside the " + std::to_string(width) + "x" +
                   std::to_string(height) + " image (0 <= X < " + std::to_string(width) +
                   ", 0 <= Y < " + std::to_string(height) + ")");
}

namespace {

DevicePixel renderOnDevice(const vk::Context& context, const Prepared& prepared, int x, int y,
                           bool verbose) {
    render::Renderer renderer(context, prepared.scene,
                              {.width = prepared.width,
                               .height = prepared.height,
                               .output = prepared.output,
                               .readDisplay = true,
                               .readLinear = true,
                               .shader = prepared.shader,
                               .file = prepared.file});
    if (verbose)
        for (const auto& line : renderer.describe())
            std::fprintf(stderr, "halfway: %s\n", line.c_str());
    const render::RenderOutput out = renderer.render(1);
    const std::size_t p = 4 * (static_cast<std::size_t>(y) * prepared.width + x);
    DevicePixel d;
    for (int c = 0; c < 3; ++c) {
        d.code[c] = out.display.rgba.at(p + c);
        d.radiance[c] = out.linear.rgba.at(p + c);
    }
    return d;
}

// −0 printed as 0: a zero component is no direction.
glm::dvec3 unsignedZeros(const glm::dvec3& v) {
    return v + glm::dvec3(0.0);
}

nlohmann::json vec(const glm::dvec3& v) {
    const glm::dvec3 u = unsignedZeros(v);
    return {u.x, u.y, u.z};
}

// A device value that is not finite (a driver fault) is null rather than NaN in the JSON.
nlohmann::json finiteOrNull(const std::array<double, 3>& v) {
    nlohmann::json a = nlohmann::json::array();
    for (double x : v)
        a.push_back(std::isfinite(x) ? nlohmann::json(x) : nlohmann::json(nullptr));
    return a;
}

std::array<int, 3> difference(const DevicePixel& device, const reference::PixelProbe& probe) {
    return {device.code[0] - probe.code[0], device.code[1] - probe.code[1],
            device.code[2] - probe.code[2]};
}

} // namespace

nlohmann::json probeJson(const reference::PixelProbe& probe,
                         const std::optional<DevicePixel>& device) {
    nlohmann::json lights = nlohmann::json::array();
    for (const reference::LightProbe& l : probe.lights)
        lights.push_back({{"index", l.index},
                          {"enabled", l.enabled},
                          {"to_light", vec(l.toLight)},
                          {"distance", l.distance},
                          {"attenuation", l.attenuation},
                          {"n_dot_l", l.nDotL},
                          {"reflect", vec(l.reflect)},
                          {"v_dot_r", l.vDotR},
                          {"halfway", vec(l.halfway)},
                          {"n_dot_h", l.nDotH},
                          {"specular", {{"phong", l.phong}, {"blinn_phong", l.blinnPhong}}},
                          {"cut_off", l.cutOff}});
    auto optionalVec = [](const std::optional<glm::dvec3>& v) {
        return v ? vec(*v) : nlohmann::json(nullptr);
    };
    nlohmann::json json = {
        {"pixel", {probe.x, probe.y}},
        {"object", probe.object ? nlohmann::json(*probe.object) : nlohmann::json(nullptr)},
        {"position", optionalVec(probe.position)},
        {"normal", optionalVec(probe.normal)},
        {"view", vec(probe.view)},
        {"lights", lights},
        {"radiance", vec(probe.radiance)},
        {"code", probe.code}};
    // The maps, where the hit object has them: the normal before and after its normal map.
    if (probe.normalMapTexel)
        json["normal_map"] = {{"texel", vec(*probe.normalMapTexel)},
                              {"normal_before", optionalVec(probe.surfaceNormal)},
                              {"normal_after", optionalVec(probe.normal)}};
    if (probe.specularMap) json["specular_map"] = vec(*probe.specularMap);
    if (device)
        json["device"] = {{"code", device->code},
                          {"radiance", finiteOrNull(device->radiance)},
                          {"code_difference", difference(*device, probe)}};
    return json;
}

namespace {

std::string format(double x) {
    char text[32];
    std::snprintf(text, sizeof text, "%.6g", x);
    return text;
}

std::string format(const glm::dvec3& v) {
    const glm::dvec3 u = unsignedZeros(v);
    char text[96];
    std::snprintf(text, sizeof text, "(%11.6g, %11.6g, %11.6g)", u.x, u.y, u.z);
    return text;
}

template <typename T> std::string format(const std::array<T, 3>& v) {
    return format(glm::dvec3(v[0], v[1], v[2]));
}

void printTable(const reference::PixelProbe& probe, const DevicePixel& device) {
    auto row = [](const char* indent, const char* label, const std::string& value) {
        std::printf("%s%-*s %s\n", indent, 16 - int(std::char_traits<char>::length(indent)), label,
                    value.c_str());
    };
    row("", "pixel", "(" + std::to_string(probe.x) + ", " + std::to_string(probe.y) + ")");
    row("", "object", probe.object ? std::to_string(*probe.object) : "none (background)");
    if (probe.position) row("", "position", format(*probe.position));
    if (probe.normal) row("", "normal", format(*probe.normal));
    if (probe.normalMapTexel) {
        row("", "normal map", format(*probe.normalMapTexel));
        row("  ", "N before", format(*probe.surfaceNormal));
        row("  ", "N after", format(*probe.normal));
    }
    if (probe.specularMap) row("", "specular map", format(*probe.specularMap));
    row("", "view", format(probe.view));
    for (const reference::LightProbe& l : probe.lights) {
        row("", ("light " + std::to_string(l.index)).c_str(), l.enabled ? "on" : "off");
        row("  ", "to_light", format(l.toLight));
        row("  ", "distance", format(l.distance));
        row("  ", "attenuation", format(l.attenuation));
        row("  ", "N.L", format(l.nDotL));
        row("  ", "R", format(l.reflect));
        row("  ", "V.R", format(l.vDotR));
        row("  ", "H", format(l.halfway));
        row("  ", "N.H", format(l.nDotH));
        row("  ", "phong", format(l.phong));
        row("  ", "blinn-phong", format(l.blinnPhong));
        row("  ", "cut off", l.cutOff ? "yes (N.L > 0, V.R <= 0, N.H > 0)" : "no");
    }
    row("", "radiance", format(probe.radiance));
    row("", "code", format(probe.code));
    row("", "device code", format(device.code));
    row("", "device radiance", format(device.radiance));
    row("", "device - code", format(difference(device, probe)));
}

int runProbe(const ProbeArgs& args) {
    const Pixel pixel = parsePixel(args.pixel, "--pixel");
    Prepared prepared = prepare(args.scene, args.options);
    checkPixel(pixel, "--pixel", args.pixel, prepared.width, prepared.height);
    const int x = static_cast<int>(pixel.x), y = static_cast<int>(pixel.y);
    const reference::PixelProbe probe = reference::probePixel(
        prepared.scene,
        {.width = prepared.width, .height = prepared.height, .output = prepared.output}, x, y);

    vk::Context context = openDevice(args.options, prepared);
    const DevicePixel device = renderOnDevice(context, prepared, x, y, args.options.verbose);
    if (args.json)
        std::cout << probeJson(probe, device).dump() << std::endl;
    else
        printTable(probe, device);
    return validationExit(context);
}

} // namespace

void addProbeCommand(CLI::App& app, Action& action) {
    auto args = std::make_shared<ProbeArgs>();
    CLI::App* command = app.add_subcommand(
        "probe", "What one pixel sees and why: the reference's vectors, factors, radiance and "
                 "code, beside the device's code");
    command->add_option("scene", args->scene, "Scene file (JSON)")->required();
    addRenderOptions(*command, args->options);
    addShaderOptions(*command, args->options);
    command
        ->add_option("--pixel", args->pixel,
                     "X,Y: the pixel (its centre; row 0 at the top, as in --png), inside the image")
        ->required();
    command->add_flag("--json", args->json, "Print one JSON object on stdout instead of a table");
    command->callback([args, &action] { action = [args] { return runProbe(*args); }; });
}

} // namespace halfway::app
