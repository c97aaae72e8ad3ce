// One scene rendered on the device and with the CPU reference under the same settings, and the
// error between them: what `halfway compare` prints and what the device tests assert.
#pragma once

#include <memory>
#include <optional>

#include "image/image.h"
#include "reference/compare.h"
#include "reference/reference.h"
#include "render/renderer.h"
#include "scene/scene.h"
#include "vk/context.h"

namespace halfway::app {

// The reference's half of a comparison: the scene as compared (mipmaps off), the reference's
// options matched to the device, its image and display codes.
struct ReferenceImage {
    scene::Scene scene;
    reference::Options options;
    reference::Result result;
    image::Image8 display;
    // The device's sRGB decode against the exact curve; only for scenes whose textures it
    // decodes (an sRGB-encoded texture, texture_decode hardware).
    std::optional<reference::DecodeError> decode;
};

// The reference of `scene` at width×height as docs/shading.md's "Accuracy tolerances" asks for
// a comparison with the device: mipmaps off (the reference filters level 0 only), texels decoded
// through the device's own sRGB decode, the filtering slack of its subTexelPrecisionBits. Render
// the device's side from `.scene`.
// `envelope` false leaves the envelope out of the result (options keep its slack, for
// reference::addEnvelope where it is needed).
ReferenceImage renderReference(const vk::Context& context, scene::Scene scene,
                               const scene::ResolvedOutput& output, int width, int height,
                               bool envelope = true);

struct Comparison {
    reference::ErrorFigures figures;
    render::RenderOutput device; // display and linear
    reference::Result reference;
    image::Image8 referenceDisplay;
    // The device's sRGB decode against the exact curve; only for scenes whose textures it
    // decodes (an sRGB-encoded texture, texture_decode hardware).
    std::optional<reference::DecodeError> decode;
};

// Renders `scene` at width×height on the device and with the reference (renderReference), and
// compares them. With `resources`, the device
// renders over the cache's resources for the scene (bench: one per scene, not per comparison).
// With `file` (a learner's shading) only the display codes are compared: what its shader writes
// is radiance only where it does not encode.
Comparison compareWithReference(const vk::Context& context, scene::Scene scene,
                                const scene::ResolvedOutput& output, int width, int height,
                                const reference::Tolerances& tolerances,
                                scene::ShaderKind shader = scene::ShaderKind::Specialized,
                                render::SceneResourcesCache* resources = nullptr,
                                std::shared_ptr<const render::ForwardShading> file = nullptr);

} // namespace halfway::app
