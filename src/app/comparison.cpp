// Device against reference: the reference options matched to the device, then the figures.
#include "app/comparison.h"

#include <algorithm>
#include <cmath>

#include "render/decode_table.h"

namespace halfway::app {
namespace {

bool decodesSrgbTextures(const scene::Scene& scene, const scene::ResolvedOutput& output) {
    if (!scene::implies(output.textureDecode).srgbView) return false; // the sampler decodes
    return std::any_of(scene.objects.begin(), scene.objects.end(), [](const scene::Quad& q) {
        const auto& texture = q.material.texture;
        return texture && texture->encoding == scene::TextureEncoding::Srgb;
    });
}

} // namespace

Comparison compareWithReference(const vk::Context& context, scene::Scene scene,
                                const scene::ResolvedOutput& output, int width, int height,
                                const reference::Tolerances& tolerances, scene::ShaderKind shader,
                                render::SceneResourcesCache* resources,
                                std::shared_ptr<const render::ForwardShading> file) {
    for (auto& object : scene.objects)
        if (object.material.texture) object.material.texture->mipmaps = false;

    Comparison result;
    const render::RenderSettings settings{.width = width,
                                          .height = height,
                                          .output = output,
                                          .readDisplay = true,
                                          .readLinear = true,
                                          .shader = shader,
                                          .file = file};
    result.device =
        (resources ? render::Renderer(context, resources->resources(scene), scene, settings)
                   : render::Renderer(context, scene, settings))
            .render(1);

    const int subTexelBits = int(context.properties.limits.subTexelPrecisionBits);
    reference::Options options{.width = width,
                               .height = height,
                               .output = output,
                               .uvSlackTexels = std::ldexp(1.0, -subTexelBits),
                               .subTexelBits = subTexelBits,
                               .filteredUnormSlack = 1.0 / 255};
    // The table is read back from the device only where a texture goes through it.
    if (decodesSrgbTextures(scene, output)) {
        options.srgbDecode = render::readSrgbDecodeTable(context);
        result.decode = reference::decodeError(options.srgbDecode);
    }
    result.reference = reference::render(scene, options);
    result.referenceDisplay = reference::encodeDisplay(result.reference, output);
    result.figures =
        reference::compareImages(result.reference, result.referenceDisplay, result.device.linear,
                                 result.device.display, tolerances, &output, file != nullptr);
    return result;
}

} // namespace halfway::app
