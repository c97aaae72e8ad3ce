// Device against reference: the reference options matched to the device, then the figures.
#include "app/comparison.h"

#include <algorithm>
#include <cmath>

#include "render/decode_table.h"

namespace halfway::app {
namespace {

bool decodesSrgbTextures(const scene::Scene& scene, const scene::ResolvedOutput& output) {
    const bool albedo = scene::implies(output.textureDecode).srgbView; // the sampler decodes
    const bool maps = output.maps == scene::Maps::On;
    return std::any_of(scene.objects.begin(), scene.objects.end(), [&](const scene::Quad& q) {
        const scene::Material& m = q.material;
        const bool map = (m.normalMap && scene::decodesAsSrgb(*m.normalMap, output)) ||
                         (m.specularMap && scene::decodesAsSrgb(*m.specularMap, output));
        return (albedo && m.texture && m.texture->encoding == scene::TextureEncoding::Srgb) ||
               (maps && map);
    });
}

} // namespace

ReferenceImage renderReference(const vk::Context& context, scene::Scene scene,
                               const scene::ResolvedOutput& output, int width, int height,
                               bool envelope) {
    for (auto& object : scene.objects)
        for (auto* texture :
             {&object.material.texture, &object.material.normalMap, &object.material.specularMap})
            if (*texture) (*texture)->mipmaps = false;
    ReferenceImage r{.scene = std::move(scene)};
    const int subTexelBits = int(context.properties.limits.subTexelPrecisionBits);
    r.options = {.width = width,
                 .height = height,
                 .output = output,
                 .uvSlackTexels = std::ldexp(1.0, -subTexelBits),
                 .subTexelBits = subTexelBits,
                 .filteredUnormSlack = 1.0 / 255};
    // The table is read back from the device only where a texture goes through it.
    if (decodesSrgbTextures(r.scene, output)) {
        r.options.srgbDecode = render::readSrgbDecodeTable(context);
        r.decode = reference::decodeError(r.options.srgbDecode);
    }
    reference::Options options = r.options;
    if (!envelope) options.uvSlackTexels = 0;
    r.result = reference::render(r.scene, options);
    r.display = reference::encodeDisplay(r.result, output);
    return r;
}

Comparison compareWithReference(const vk::Context& context, scene::Scene scene,
                                const scene::ResolvedOutput& output, int width, int height,
                                const reference::Tolerances& tolerances, scene::ShaderKind shader,
                                render::SceneResourcesCache* resources,
                                std::shared_ptr<const render::ForwardShading> file) {
    ReferenceImage ref = renderReference(context, std::move(scene), output, width, height);
    Comparison result;
    const render::RenderSettings settings{.width = width,
                                          .height = height,
                                          .output = output,
                                          .readDisplay = true,
                                          .readLinear = true,
                                          .shader = shader,
                                          .file = file};
    result.device =
        (resources ? render::Renderer(context, resources->resources(ref.scene), ref.scene, settings)
                   : render::Renderer(context, ref.scene, settings))
            .render(1);
    result.figures =
        reference::compareImages(ref.result, ref.display, result.device.linear,
                                 result.device.display, tolerances, &output, file != nullptr);
    result.decode = ref.decode;
    result.reference = std::move(ref.result);
    result.referenceDisplay = std::move(ref.display);
    return result;
}

} // namespace halfway::app
