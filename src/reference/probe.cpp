// The pixel probe and the cut-off mask: reference::PixelTracer's hit and radiance, each light's
// terms through shaders/shading.h's functions.
#include "reference/probe.h"

#include <algorithm>
#include <cmath>
#include <string>
#include <utility>

#include "base/error.h"
#include "base/parallel.h"
#include "shading.h"
#include "shading/shading_constants.h"

namespace halfway::reference {
namespace {

using glm::dvec3;

// A hit surface as the shading sees it.
struct Surface {
    dvec3 normal, view; // the normal map's normal where the quad has one
    double shininess;
    bool mapped = false; // the normal is a normal map's (mappedLightFactors)
};

// One light's terms at the surface, from toLight = light − P and the light's height over the
// plane as the reference forms them. The distance terms, the attenuation, V·R and both factors
// come from shading.h's functions, so that they are the numbers the radiance (and the GPU) use.
// None is NaN (see LightProbe's degenerate cases).
LightProbe probeLight(const scene::Scene& scene, const Surface& s, dvec3 toLight, double height) {
    const shading::LightGeometry g = s.mapped ? shading::mappedGeometry(s.normal, toLight, height)
                                              : shading::lightGeometry(toLight, height);
    const double minDistance2 = scene.minLightDistance * scene.minLightDistance;
    const double invMinDistance = 1.0 / scene.minLightDistance;
    LightProbe p;
    p.toLight = toLight * g.invD;
    p.distance = std::sqrt(glm::dot(toLight, toLight));
    p.attenuation = shading::attenuationFactor(shading::attenuationConstant(scene.attenuation), g,
                                               minDistance2, invMinDistance);
    p.nDotL = g.nl;
    p.reflect = 2 * g.nl * s.normal - p.toLight;
    p.vDotR = shading::phongCosine(s.normal, s.view, toLight, g);
    const dvec3 sum = p.toLight + s.view;
    // The threshold is specularFactor's: below it the shading has no halfway vector either.
    if (glm::dot(sum, sum) > 1e-12) {
        p.halfway = glm::normalize(sum);
        p.nDotH = glm::dot(s.normal, p.halfway);
    }
    // Each model's factor alone: lightFactors without attenuation gives spec as docs/shading.md
    // defines it (0 for a light in or under the plane).
    auto factor = [&](int model) {
        const auto factors = s.mapped ? shading::mappedLightFactors : shading::lightFactors;
        return factors(model, shading::kAttenuationNone, s.normal, s.view, toLight, height,
                       s.shininess, referenceExponent(s.shininess), minDistance2, invMinDistance)
            .specular;
    };
    p.phong = factor(shading::kSpecularPhong);
    p.blinnPhong = factor(shading::kSpecularBlinnPhong);
    // The same test as the cut-off view's (shading.h), on the probe's own cosines.
    p.cutOff = shading::phongCutOff({.nl = p.nDotL, .vr = p.vDotR, .nh = p.nDotH});
    return p;
}

Surface surfaceAt(const scene::Scene& scene, const PixelTracer& tracer, const SurfaceHit& hit) {
    const scene::Quad& quad = scene.objects.at(hit.object);
    const SurfaceMaps maps = tracer.maps(hit);
    // V as the reference's radiance forms it.
    return {maps.normal, glm::normalize(-hit.point), quad.material.specular.shininess,
            maps.normalTexel.has_value()};
}

} // namespace

PixelProber::PixelProber(const scene::Scene& scene, const Options& options,
                         std::vector<bool> lightOn)
    : scene_(scene), options_(options), lightOn_(std::move(lightOn)) {
    if (!lightOn_.empty() && lightOn_.size() != scene.lights.size())
        throw Error(ExitCode::Internal, "probe: " + std::to_string(lightOn_.size()) +
                                            " light switches for " +
                                            std::to_string(scene.lights.size()) + " lights");
    if (std::find(lightOn_.begin(), lightOn_.end(), false) == lightOn_.end()) lightOn_.clear();
    tracer_ = std::make_unique<PixelTracer>(scene_, options_);
    if (!lightOn_.empty()) {
        lit_ = std::make_unique<scene::Scene>(scene);
        lit_->lights.clear();
        for (std::size_t i = 0; i < scene.lights.size(); ++i)
            if (lightOn_[i]) lit_->lights.push_back(scene.lights[i]);
        litTracer_ = std::make_unique<PixelTracer>(*lit_, options_);
    }
}

PixelProber::~PixelProber() = default;

PixelProbe PixelProber::probe(int x, int y) const {
    const SurfaceHit hit = tracer_->trace(x, y);
    PixelProbe probe{.x = x, .y = y};
    probe.view = -glm::normalize(hit.ray);
    if (hit.object >= 0) {
        const Surface surface = surfaceAt(scene_, *tracer_, hit);
        const SurfaceMaps maps = tracer_->maps(hit);
        probe.object = hit.object;
        probe.position = hit.point + scene_.camera.position;
        probe.normal = surface.normal;
        probe.surfaceNormal = scene_.objects.at(hit.object).normal;
        probe.normalMapTexel = maps.normalTexel;
        probe.specularMap = maps.specularFactor;
        probe.view = surface.view;
        for (std::size_t i = 0; i < scene_.lights.size(); ++i) {
            LightProbe light =
                probeLight(scene_, surface, tracer_->toLight(hit, i), tracer_->lightHeight(hit, i));
            light.index = static_cast<int>(i);
            light.enabled = lightOn_.empty() || lightOn_[i];
            probe.lights.push_back(light);
        }
    }
    // The lit scene has the same camera and objects, so its trace of the pixel is this one.
    probe.radiance = litTracer_ ? litTracer_->radiance(hit) : tracer_->radiance(hit);
    for (int c = 0; c < 3; ++c)
        probe.code[c] = encodeCode(probe.radiance[c], options_.output);
    return probe;
}

PixelProbe probePixel(const scene::Scene& scene, const Options& options, int x, int y,
                      const std::vector<bool>& lightOn) {
    return PixelProber(scene, options, lightOn).probe(x, y);
}

std::vector<std::uint8_t> cutOffMask(const scene::Scene& scene, const Options& options) {
    const PixelTracer tracer(scene, options);
    const int w = options.width, h = options.height;
    std::vector<std::uint8_t> mask(static_cast<std::size_t>(w) * h, 0);
    auto maskRow = [&](int y) {
        for (int x = 0; x < w; ++x) {
            const SurfaceHit hit = tracer.trace(x, y);
            if (hit.object < 0) continue;
            const Surface surface = surfaceAt(scene, tracer, hit);
            for (std::size_t i = 0; i < scene.lights.size(); ++i) {
                if (probeLight(scene, surface, tracer.toLight(hit, i), tracer.lightHeight(hit, i))
                        .cutOff) {
                    mask[static_cast<std::size_t>(y) * w + x] = 1;
                    break;
                }
            }
        }
    };
    // Rows handed out one at a time, as reference::render() does: disjoint pixels per worker.
    parallelFor(std::size_t(h), 1, [&](std::size_t y) { maskRow(int(y)); });
    return mask;
}

} // namespace halfway::reference
