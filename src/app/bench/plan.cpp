// The sweep's configurations and the scenes they render.
#include "app/bench/plan.h"

#include <algorithm>
#include <cstdio>
#include <sstream>

#include "base/error.h"

namespace halfway::app::bench {
namespace {

// The output encodings of the encoding sweep, from the gamma modes' table: each mode, with
// every curve where a curve is applied (shader, compute, twice) and every intermediate where
// the compute pass reads one.
std::vector<scene::ResolvedOutput> allEncodings() {
    std::vector<scene::ResolvedOutput> encodings;
    for (auto gamma : scene::values<scene::GammaMode>()) {
        const scene::GammaImplies implies = scene::implies(gamma);
        const std::vector<scene::Intermediate> intermediates =
            implies.computePass ? scene::values<scene::Intermediate>()
                                : std::vector<scene::Intermediate>{scene::Intermediate::Rgba16f};
        const std::vector<scene::Transfer> transfers =
            implies.shaderEncodes || implies.computePass
                ? scene::values<scene::Transfer>()
                : std::vector<scene::Transfer>{scene::Transfer::Srgb};
        for (auto intermediate : intermediates)
            for (auto transfer : transfers)
                encodings.push_back(
                    {.gamma = gamma, .transfer = transfer, .intermediate = intermediate});
    }
    return encodings;
}

std::string lightsLabel(int lights) {
    return lights < 0 ? "scene" : std::to_string(lights);
}

// `count` lights from the scene's: replicas step back along −z so that none coincide, and
// colours scale by base/count so the scene's total light output stays the same (the error
// then measures the encoding, not a saturated image).
std::vector<scene::Light> deriveLights(const std::vector<scene::Light>& base, int count) {
    std::vector<scene::Light> lights;
    const double scale = double(base.size()) / count;
    for (int i = 0; i < count; ++i) {
        scene::Light light = base[std::size_t(i) % base.size()];
        light.position.z -= 0.5 * double(std::size_t(i) / base.size());
        light.color *= scale;
        lights.push_back(light);
    }
    return lights;
}

} // namespace

std::vector<Size> parseSizes(const std::string& text) {
    std::vector<Size> sizes;
    std::stringstream stream(text);
    for (std::string item; std::getline(stream, item, ',');) {
        Size s;
        char x = 0, extra = 0;
        if (std::sscanf(item.c_str(), "%d%c%d%c", &s.width, &x, &s.height, &extra) != 3 ||
            (x != 'x' && x != 'X'))
            throwInput("--sizes: \"" + item + "\" is not WIDTHxHEIGHT");
        if (s.width < 1 || s.height < 1)
            throwInput("--sizes: \"" + item + "\": both sides must be at least 1");
        sizes.push_back(s);
    }
    if (sizes.empty()) throwInput("--sizes: give at least one WIDTHxHEIGHT");
    return sizes;
}

std::string encodingLabel(const scene::ResolvedOutput& o) {
    std::string label(scene::name(o.gamma));
    const scene::GammaImplies implies = scene::implies(o.gamma);
    if (implies.computePass) label += "/" + std::string(scene::name(o.intermediate));
    if (implies.shaderEncodes || implies.computePass) {
        label += "/" + std::string(scene::name(o.transfer));
        if (o.transfer == scene::Transfer::Power) {
            char value[32];
            std::snprintf(value, sizeof value, "%g", o.gammaValue);
            label += value;
        }
    }
    return label;
}

std::string configKey(const Config& c, bool withSize) {
    std::string key =
        encodingLabel(c.output) + "|" + std::string(scene::name(c.decode)) + "|" +
        std::string(scene::name(c.specular)) + "|" + lightsLabel(c.lights) +
        (c.shader == scene::ShaderKind::Specialized ? ""
                                                    : "|" + std::string(scene::name(c.shader)));
    return withSize ? key + "|" + c.size.text() : key;
}

scene::Scene configScene(const scene::Scene& base, const Config& c) {
    scene::Scene s = base;
    for (auto& object : s.objects)
        object.material.specular.model = c.specular;
    if (c.lights >= 0) s.lights = deriveLights(base.lights, c.lights);
    return s;
}

void Plan::add(const Config& c, const std::string& sweep) {
    auto [it, fresh] = index.try_emplace(configKey(c, true), configs.size());
    if (fresh) {
        configs.push_back(c);
        sweeps.emplace_back();
    }
    auto& list = sweeps[it->second];
    if (std::find(list.begin(), list.end(), sweep) == list.end()) list.push_back(sweep);
}

Plan makePlan(const std::vector<Size>& sizes, const std::vector<Size>& scalingSizes,
              std::size_t sceneLights) {
    Plan plan;
    const Config base{.size = sizes.front()};
    for (const Size& size : sizes)
        for (const auto& encoding : allEncodings()) {
            Config c = base;
            c.output = encoding;
            c.size = size;
            plan.add(c, "encoding");
        }
    for (auto decode : scene::values<scene::TextureDecode>()) {
        Config c = base;
        c.decode = decode;
        plan.add(c, "decode");
    }
    for (auto model : scene::values<scene::SpecularModel>()) {
        Config c = base;
        c.specular = model;
        plan.add(c, "specular");
    }
    // The light counts through both pipelines: what a light costs each.
    if (sceneLights > 0)
        for (scene::ShaderKind shader : {scene::ShaderKind::Specialized, scene::ShaderKind::Uber})
            for (int count : {1, 4, 16, 64}) {
                Config c = base;
                // The scene's own count is the default configuration, not a derived scene.
                c.lights = std::size_t(count) == sceneLights ? -1 : count;
                c.shader = shader;
                plan.add(c, shader == scene::ShaderKind::Uber ? "shader-lights" : "lights");
            }
    for (const Size& size : scalingSizes) {
        Config c = base;
        c.size = size;
        plan.add(c, "size");
    }
    // What specialization buys: the default configuration through the uber baseline, at every
    // size, beside the specialized rows of the same settings.
    for (const Size& size : sizes)
        for (scene::ShaderKind shader : {scene::ShaderKind::Specialized, scene::ShaderKind::Uber}) {
            Config c = base;
            c.size = size;
            c.shader = shader;
            plan.add(c, "shader");
        }
    return plan;
}

} // namespace halfway::app::bench
