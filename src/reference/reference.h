// The CPU reference renderer: docs/shading.md evaluated in double precision for quad scenes,
// through the same shading description the shaders use (shaders/shading.h). Knows no Vulkan.
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <optional>
#include <vector>

#include "image/image.h"
#include "scene/scene.h"

namespace halfway::reference {

struct Options {
    int width = 1280, height = 720;
    scene::ResolvedOutput output;
    // Linear value of each 8-bit sRGB code as the device's sampler decodes it (docs/shading.md,
    // "Accuracy tolerances": textured comparisons use the device's own decode). Default: the exact
    // curve.
    std::array<double, 256> srgbDecode = exactSrgbDecodeTable();
    // The device's filtering slack (docs/shading.md, "Accuracy tolerances"). uvSlackTexels: how
    // far, in texels of level 0, the device's sample position may lie from the exact one (attribute
    // interpolation); > 0 makes render() fill Result's envelope. subTexelBits: 0 exact bilinear
    // weights, else the fractional position is rounded to the nearest 2^-bits, as a device with
    // that subTexelPrecisionBits does.
    double uvSlackTexels = 0;
    int subTexelBits = 0;
    // With the envelope: how far a device's filtered value of an 8-bit UNORM texture may be
    // off (lavapipe filters those in 8-bit fixed point, ~1/255), before any shader decode.
    double filteredUnormSlack = 0;
    static std::array<double, 256> exactSrgbDecodeTable();
};

struct Result {
    int width = 0, height = 0;
    std::vector<double> radiance;  // linear RGB, 3 per pixel, row 0 = top
    std::vector<std::int32_t> hit; // object index per pixel, −1 for background
    // 1: next to an object edge — another object in the 3×3 neighbourhood, or a visibility
    // boundary within VisibilityMargin's margin of the centre — or, with shininess < 1, next to
    // Phong's cut-off.
    std::vector<std::uint8_t> edge;
    // Per channel the least and greatest radiance over the sample positions within
    // uvSlackTexels of the exact one (a 3×3 pattern of offsets); equal to radiance where no
    // texture is hit. Empty when uvSlackTexels is 0.
    std::vector<double> radianceLow, radianceHigh;
    bool hasEnvelope() const { return !radianceLow.empty(); }
};

// Renders the scene. Textures are loaded (file) or generated (builtin) here; they are sampled
// without mipmaps, nearest or bilinear with wrap-repeat, decoded per texture_decode
// (docs/shading.md), with the options' sub-texel rounding and envelope.
Result render(const scene::Scene& scene, const Options& options);

// Adds render()'s envelope (options.uvSlackTexels > 0) to a `result` rendered without one, at
// the pixels `where` marks (one byte a pixel, row 0 at the top); elsewhere low = high = the
// radiance. A comparison of display codes needs it only where the device's code differs from
// the reference's: the envelope holds the radiance, so an equal code is within it anyway.
void addEnvelope(const scene::Scene& scene, const Options& options, Result& result,
                 const std::vector<std::uint8_t>& where);

// One pixel as render() traces it: the ray through the pixel's centre and what it hits.
// Positions are camera-relative, as render() forms them (the world position is point +
// camera.position).
struct SurfaceHit {
    int object = -1;     // index in scene.objects; −1: the background
    glm::dvec3 ray{0};   // docs/shading.md's ray through the centre (its component along f is 1)
    glm::dvec3 point{0}; // P
    glm::dvec2 plane{0}; // P − the quad's centre along its tangent and bitangent
};

// What a hit's maps give (reference::render()'s numbers): the normal map's filtered texel and
// the world normal it makes (the quad's own without one), the specular map's factor.
struct SurfaceMaps {
    std::optional<glm::dvec3> normalTexel;
    glm::dvec3 normal{0};
    std::optional<glm::dvec3> specularFactor;
};

// render()'s tracing and shading of single pixels, for those who ask about one pixel at a time
// (reference/probe.h): the same code render() runs, so its answers are render()'s. Textures are
// loaded once, by the constructor; `scene` must outlive the tracer.
class PixelTracer {
  public:
    PixelTracer(const scene::Scene& scene, const Options& options);
    ~PixelTracer();
    PixelTracer(const PixelTracer&) = delete;
    PixelTracer& operator=(const PixelTracer&) = delete;

    // Pixel (x, y) of options.width × options.height, row 0 at the top.
    SurfaceHit trace(int x, int y) const;
    // The pixel's radiance as render() gives it: the background where nothing is hit.
    glm::dvec3 radiance(const SurfaceHit& hit) const;
    // Light i's position − P and its height n·(light − centre) over the hit quad's plane, as the
    // shading forms them (a hit only).
    glm::dvec3 toLight(const SurfaceHit& hit, std::size_t light) const;
    double lightHeight(const SurfaceHit& hit, std::size_t light) const;
    // The maps at a hit, as its radiance reads them (with --maps off, none).
    SurfaceMaps maps(const SurfaceHit& hit) const;

  private:
    struct Impl;
    std::unique_ptr<const Impl> impl_;
};

// The integerExponent the reference shades `shininess` with: the integer itself when it is one
// that powInteger takes (1 to 2047), by repeated squaring, else 0 (pow). Both are exact to a few
// units in the last place of a double; squaring costs a third of pow, and a reference's
// envelope on a floor with maps shades each pixel some seventy times.
int referenceExponent(double shininess);

// docs/shading.md's exact display encoding of the reference radiance (round to nearest).
image::Image8 encodeDisplay(const Result& result, const scene::ResolvedOutput& output);
// The same for one linear value: the exact 8-bit code of mode `gamma` (off: 255·x).
std::uint8_t encodeCode(double linear, const scene::ResolvedOutput& output);

} // namespace halfway::reference
