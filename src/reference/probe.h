// What one pixel sees and why (`halfway probe`, the window's probe), and the reference's mask of
// Phong's cut-off: plain data in double, from the CPU reference and shaders/shading.h. No Vulkan.
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <optional>
#include <vector>

#include <glm/glm.hpp>

#include "reference/reference.h"
#include "scene/scene.h"

namespace halfway::reference {

// One light's terms at a surface point (docs/shading.md, "What every pixel equals").
struct LightProbe {
    int index = 0;          // in scene.lights
    bool enabled = true;    // false: listed for its geometry, left out of the radiance
    glm::dvec3 toLight{0};  // L, unit; (0, 0, 0) for a light at P, which has no direction
    double distance = 0;    // d = |light − P|
    double attenuation = 0; // att(d) of the scene's attenuation, d kept from min_light_distance
    double nDotL = 0;       // h/d, or N·L with a normal map's N (signed; at most 1)
    glm::dvec3 reflect{0};  // R = 2(N·L)N − L
    double vDotR = 0;       // V·R as Phong's term forms it
    // H = normalize(L + V); (0, 0, 0) where L + V is (nearly) zero, that is L = −V: no halfway
    // vector, as the shading has none there (N·H is then 0, Blinn-Phong's factor 0).
    glm::dvec3 halfway{0};
    double nDotH = 0;
    // spec of each model at the material's shininess (attenuation and colour not applied), as
    // shading.h's lightFactors gives it whatever the model in force: 0 for a light in or under
    // the plane.
    double phong = 0, blinnPhong = 0;
    bool cutOff = false; // N·L > 0, V·R ≤ 0 and N·H > 0: Phong's term is cut, Blinn-Phong's not
};

struct PixelProbe {
    int x = 0, y = 0;
    std::optional<int> object; // index in scene.objects; none on the background
    // With an object: P in world coordinates and N, the normal the shading uses (its normal
    // map's where it has one). `view` is V = normalize(camera − P), unit, towards the camera; on
    // the background, the reversed ray through the pixel's centre.
    std::optional<glm::dvec3> position, normal;
    // With an object: the quad's own normal (N before the normal map), the normal map's filtered
    // texel (none without one, or with --maps off) and the specular map's factor of the
    // specular colour (likewise).
    std::optional<glm::dvec3> surfaceNormal, normalMapTexel, specularMap;
    glm::dvec3 view{0};
    std::vector<LightProbe> lights; // scene order; empty on the background
    glm::dvec3 radiance{0};         // the reference's (render()'s) linear radiance
    std::array<int, 3> code{};      // the reference's display code under options.output
};

// Pixels (x, y) (the centre, row 0 at the top) of an options.width × options.height image of
// `scene`, as reference::render() traces and shades them (PixelTracer), with options.output's
// display code. `lightOn` (empty: every light) switches lights off as the window does: an off
// light is listed with enabled false and adds nothing to the radiance. Textures are loaded once,
// by the constructor, so that a caller probing pixel after pixel (the window) keeps one; `scene`
// must outlive it. Throws (Internal) for a lightOn of the wrong size, and probe() for a pixel
// outside the image: callers check user input first.
class PixelProber {
  public:
    PixelProber(const scene::Scene& scene, const Options& options, std::vector<bool> lightOn = {});
    ~PixelProber();
    PixelProbe probe(int x, int y) const;

  private:
    const scene::Scene& scene_;
    Options options_;
    std::vector<bool> lightOn_;
    std::unique_ptr<PixelTracer> tracer_;
    // With a light off: the scene as the window renders it (the lights that are off removed),
    // which gives the radiance.
    std::unique_ptr<scene::Scene> lit_;
    std::unique_ptr<PixelTracer> litTracer_;
};

// One pixel: PixelProber(scene, options, lightOn).probe(x, y).
PixelProbe probePixel(const scene::Scene& scene, const Options& options, int x, int y,
                      const std::vector<bool>& lightOn = {});

// The reference's cut-off mask of an options.width × options.height image, row 0 at the top:
// 1 where some light has N·L > 0, V·R ≤ 0 and N·H > 0 at the pixel (LightProbe::cutOff), else 0
// (the background too).
std::vector<std::uint8_t> cutOffMask(const scene::Scene& scene, const Options& options);

} // namespace halfway::reference
