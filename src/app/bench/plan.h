// halfway bench's plan: the configurations of the sweep, one axis at a time around the default.
#pragma once

#include <map>
#include <string>
#include <vector>

#include "scene/scene.h"

namespace halfway::app::bench {

struct Size {
    int width = 0, height = 0;
    std::string text() const { return std::to_string(width) + "x" + std::to_string(height); }
    double pixels() const { return double(width) * height; }
    bool operator==(const Size&) const = default;
};

// "WxH,WxH,..." (--sizes); throws Error(BadInput) naming the item that is not a size.
std::vector<Size> parseSizes(const std::string& text);

// One point of the sweep. `lights` is the light count of the derived scene, or -1 for the
// scene's own lights.
struct Config {
    scene::ResolvedOutput output;
    scene::TextureDecode decode = scene::TextureDecode::Hardware;
    scene::SpecularModel specular = scene::SpecularModel::BlinnPhong;
    int lights = -1;
    Size size;
    scene::ShaderKind shader = scene::ShaderKind::Specialized; // --shader
};

// "compute/rgba16f/power2.2": the encoding as the CSV and the report name it.
std::string encodingLabel(const scene::ResolvedOutput& output);

// Identifies a configuration apart from its size (the error cache's key) or with it.
std::string configKey(const Config& c, bool withSize);

// The base scene as the configuration renders it: its specular model, its light count.
scene::Scene configScene(const scene::Scene& base, const Config& c);

// Each configuration once, with every sweep it belongs to, in the order first added.
struct Plan {
    std::vector<Config> configs;
    std::vector<std::vector<std::string>> sweeps;
    std::map<std::string, std::size_t> index;
    void add(const Config& c, const std::string& sweep);
};

// The sweeps: encoding (at every size), decode, specular, lights and shader-lights (the
// specialized and the uber pipelines at 1, 4, 16, 64 lights), size (`scalingSizes`), shader
// (both pipelines at every size). `sceneLights`: the scene's own light count.
Plan makePlan(const std::vector<Size>& sizes, const std::vector<Size>& scalingSizes,
              std::size_t sceneLights);

} // namespace halfway::app::bench
