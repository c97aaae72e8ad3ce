// The scene description of the contract (docs/scene-format.md): plain data in double precision,
// loaded from JSON. Knows no Vulkan.
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <glm/glm.hpp>

#include "scene/settings.h"

namespace halfway::scene {

enum class TextureEncoding { Srgb, Linear };
enum class TextureFilter { Linear, Nearest };

struct Camera {
    glm::dvec3 position{0, 0, 3};
    glm::dvec3 target{0, 0, 0};
    glm::dvec3 up{0, 1, 0};
    double fovY = 45; // degrees
    double near = 0.1;
    double far = 100;
};

struct Light {
    glm::dvec3 position{0};
    glm::dvec3 color{1};
};

// A material's texture or map.
struct Texture {
    std::filesystem::path file; // absolute, resolved against the scene's folder; empty for builtin
    std::string builtin;        // "wood", "wood-normal", ...; empty for file
    TextureEncoding encoding = TextureEncoding::Srgb; // a map's is Linear unless the scene says

    TextureFilter filter = TextureFilter::Linear;
    bool mipmaps = true;
};

struct Specular {
    SpecularModel model = SpecularModel::BlinnPhong;
    double shininess = 32;
    glm::dvec3 color{1};
    bool fromAlbedo = false; // "color": "albedo"
};

struct Material {
    glm::dvec3 albedo{1};
    std::optional<Texture> texture;
    double ambient = 0;
    Specular specular;
    // Multiplies the specular colour (docs/shading.md, "Specular and normal maps").
    std::optional<Texture> specularMap;
    // Tangent space: x along the quad's tangent, y along normal × tangent, z along the normal.
    std::optional<Texture> normalMap;
    double normalStrength = 1; // scales the map's x and y
};

struct Quad {
    glm::dvec3 center{0};
    glm::dvec3 normal{0, 1, 0};  // unit
    glm::dvec3 tangent{1, 0, 0}; // unit, orthogonal to normal
    glm::dvec2 size{1, 1};
    glm::dvec2 uvRepeat{1, 1};
    Material material;
};

// The "output" block; empty fields fall back to the command line's or the defaults.
struct OutputOptions {
    std::optional<GammaMode> gamma;
    std::optional<Transfer> transfer;
    std::optional<double> gammaValue;
    std::optional<TextureDecode> textureDecode;
    std::optional<Intermediate> intermediate;
    std::optional<View> view;
    std::optional<MapDecode> mapDecode;
    std::optional<Maps> maps;
};

struct Scene {
    std::filesystem::path file; // where it was loaded from (for messages), may be empty
    Camera camera;
    glm::dvec3 background{0};
    Attenuation attenuation = Attenuation::InverseSquare;
    double minLightDistance = 0.01;
    OutputOptions output;
    std::vector<Light> lights;
    std::vector<Quad> objects;
};

inline constexpr int kMaxLights = 64;
inline constexpr int kMaxObjects = 256;

// Parses and validates a scene. Every error throws halfway::Error(BadInput) with a one-line
// message "FILE: KEY.PATH: problem" (for syntax errors "FILE:LINE:COLUMN: problem").
// `origin` names the text in messages and resolves relative texture paths.
Scene parseScene(std::string_view json, const std::filesystem::path& origin);
// Reads the file (exit-2 error when it cannot be read) and parses it.
Scene loadScene(const std::filesystem::path& file);
// Every file the scene was made from: its own file (when it has one) and each texture and map
// file its objects reference, once each, in order.
std::vector<std::filesystem::path> inputFiles(const Scene& scene);

// The indices of all the scene's objects, 0 to objects.size() - 1.
std::vector<int> allObjects(const Scene& scene);

// The output settings in force: command line over scene over defaults (docs/cli.md, Render options;
// docs/shading.md).
struct ResolvedOutput {
    GammaMode gamma = GammaMode::Srgb;
    Transfer transfer = Transfer::Srgb;
    double gammaValue = 2.2;
    TextureDecode textureDecode = TextureDecode::Hardware; // `none` by default when gamma is off
    Intermediate intermediate = Intermediate::Rgba16f;
    View view = View::Final;
    Maps maps = Maps::On;
    // Both maps' decode; none: each map's own encoding says.
    std::optional<MapDecode> mapDecode;
};

// Whether an 8-bit map is decoded as sRGB under `output` (a float map never is).
bool decodesAsSrgb(const Texture& map, const ResolvedOutput& output);
ResolvedOutput resolveOutput(const OutputOptions& scene, const OutputOptions& commandLine);

// The same scene moved by `offset`: camera, target, lights and objects alike (the image must
// not change; tests use it to check camera-relative precision).
Scene translated(Scene scene, const glm::dvec3& offset);

// The camera frame of docs/shading.md's "What every pixel equals" (glm::lookAt's): f forward, r
// right, u up.
struct CameraFrame {
    glm::dvec3 forward, right, up;
};
CameraFrame cameraFrame(const Camera&);

} // namespace halfway::scene
