// FrameTargets: the images and buffers of one spec, made ready for the first frame, and what a
// scene's settings make of them.
#include "render/frame_targets.h"

#include <array>
#include <cstring>

#include "base/memory.h"
#include "shading/shading_constants.h"

namespace halfway::render {
namespace {

using shading::attenuationConstant;
using shading::transferConstant;

// The clear value of the display attachment: the background as the attachment stores it.
::vk::ClearColorValue displayClearValue(const scene::Scene& scene, scene::GammaMode gamma,
                                        std::int32_t transfer, double gammaValue) {
    std::array<float, 4> value{0, 0, 0, 1};
    for (int c = 0; c < 3; ++c) {
        double x = scene.background[c];
        if (scene::implies(gamma).shaderEncodes)
            x = shading::encodeTransfer(transfer, x, gammaValue);
        value[c] = float(x);
    }
    return ::vk::ClearColorValue{.float32 = value};
}

// The linear intermediate's clear: the background's radiance.
::vk::ClearColorValue linearClearValue(const scene::Scene& scene) {
    return {.float32 = {{float(scene.background.r), float(scene.background.g),
                         float(scene.background.b), 1.0f}}};
}

// The radiance's readback buffer of targets of `extent`.
vk::Buffer createLinearReadback(const vk::Context& context, ::vk::Extent2D extent) {
    return vk::createBuffer(
        context, std::size_t(extent.width) * extent.height * vk::bytesPerTexel(kLinearFormat),
        ::vk::BufferUsageFlagBits::eTransferDst, vk::MemoryUse::Readback);
}

} // namespace

::vk::Format displayFormat(const scene::ResolvedOutput& output) {
    const scene::GammaImplies gamma = scene::implies(output.gamma);
    if (gamma.srgbAttachment) return ::vk::Format::eR8G8B8A8Srgb;
    if (!gamma.computePass) return ::vk::Format::eR8G8B8A8Unorm;
    switch (output.intermediate) {
    case scene::Intermediate::Rgba32f:
        return ::vk::Format::eR32G32B32A32Sfloat;
    case scene::Intermediate::Rgba8: // the lossy "linear 8-bit" mistake, kept to show banding
        return ::vk::Format::eR8G8B8A8Unorm;
    case scene::Intermediate::Rgba16f:
        break;
    }
    return ::vk::Format::eR16G16B16A16Sfloat;
}

// The forward pass's options for a scene and output.
ForwardOptions forwardOptions(const scene::Scene& scene, const scene::ResolvedOutput& output,
                              const ForwardShading& shading) {
    return {.attenuation = attenuationConstant(scene.attenuation),
            .encode = shading::encodeConstant(output.gamma),
            .transfer = transferConstant(output.transfer),
            .view = shading::viewConstant(output.view),
            .minLightDistance = scene.minLightDistance,
            .gammaValue = output.gammaValue,
            .shading = &shading,
            .maps = mapReading(output)};
}

TargetSpec targetSpec(const scene::ResolvedOutput& output, ::vk::Extent2D extent,
                      const ForwardTargets& formats, const Destination& destination) {
    return {.extent = extent,
            .formats = formats,
            .gamma = output.gamma,
            .transfer = transferConstant(output.transfer),
            .gammaValue = output.gammaValue,
            .destination = destination};
}

// The gamma pass's variant for targets of `spec`; none without a compute pass.
std::optional<GammaVariant> gammaVariantOf(const vk::Context& context, const TargetSpec& spec) {
    if (!scene::implies(spec.gamma).computePass) return std::nullopt;
    // A B8G8R8A8 target receives the codes by a plain copy: the shader writes them in its byte
    // order.
    const CallerImage* caller = std::get_if<CallerImage>(&spec.destination);
    const bool bgra = caller && caller->format == ::vk::Format::eB8G8R8A8Unorm;
    return gammaVariantFor(
        context, GammaVariant{.transfer = spec.transfer, .bgra = bgra ? VK_TRUE : VK_FALSE},
        spec.formats.display, spec.extent.width);
}

image::ImageF LinearReadback::read() const {
    const std::size_t floats = std::size_t(width) * height * 4;
    image::ImageF out{width, height,
                      allocating("a " + pixelsText(width, height) + " float image (read back)",
                                 floats * 4, [&] { return std::vector<float>(floats); })};
    if (buffer) std::memcpy(out.rgba.data(), buffer->mapped, out.rgba.size() * sizeof(float));
    return out;
}

std::array<float, 3> LinearReadback::at(int x, int y) const {
    std::array<float, 4> texel{};
    if (buffer)
        std::memcpy(texel.data(),
                    static_cast<const float*>(buffer->mapped) + (std::size_t(y) * width + x) * 4,
                    sizeof texel);
    return {texel[0], texel[1], texel[2]};
}

LinearReadback linearReadback(const FrameTargets& t) {
    return {t.linearReadback, int(t.spec.extent.width), int(t.spec.extent.height)};
}

image::ImageF readLinear(const FrameTargets& t) {
    return linearReadback(t).read();
}

void FrameTargets::renewLinearReadback(const vk::Context& context) {
    if (linearReadback && linearReadback.use_count() > 1)
        linearReadback = std::make_shared<vk::Buffer>(createLinearReadback(context, spec.extent));
}

FrameTargets::FrameTargets(const vk::Context& context, SceneResources& resources,
                           const scene::Scene& scene, const TargetSpec& spec,
                           FrameTargets* radiance)
    : spec(spec),
      displayClear(displayClearValue(scene, spec.gamma, spec.transfer, spec.gammaValue)),
      linearClear(linearClearValue(scene)) {
    using Usage = ::vk::ImageUsageFlagBits;
    const bool compute = scene::implies(spec.gamma).computePass;
    const OwnImage* own = std::get_if<OwnImage>(&spec.destination);
    const CallerImage* caller = std::get_if<CallerImage>(&spec.destination);
    const bool readDisplay = own && own->readDisplay;
    const ForwardTargets& formats = spec.formats;
    if (own || compute) {
        // Compute's intermediate is read through an integer view of its bits (GammaPass).
        display =
            vk::createImage(context, {.format = formats.display,
                                      .extent = spec.extent,
                                      .usage = Usage::eColorAttachment |
                                               (compute ? Usage::eSampled : Usage::eTransferSrc),
                                      .flags = compute ? ::vk::ImageCreateFlagBits::eMutableFormat
                                                       : ::vk::ImageCreateFlags{}});
        displayRest = compute       ? vk::ImageState::ComputeSampled
                      : readDisplay ? vk::ImageState::TransferSrc
                                    : vk::ImageState::ColorAttachment;
    }
    if (formats.linear && radiance && radiance->linear && radiance->spec.extent == spec.extent) {
        linear = std::move(radiance->linear);
        linearReadback = std::move(radiance->linearReadback);
        radiance->linear.reset();
        // A screenshot may still read the readback taken over: then it is a new one.
        const bool held = linearReadback.use_count() > 1;
        renewLinearReadback(context);
        linearRowsWritten = held ? 0 : radiance->linearRowsWritten;
    } else if (formats.linear) {
        linear = vk::createImage(context, {.format = kLinearFormat,
                                           .extent = spec.extent,
                                           .usage = Usage::eColorAttachment | Usage::eTransferSrc});
    }
    if (formats.depth)
        depth = vk::createImage(context, {.format = kDepthFormat,
                                          .extent = spec.extent,
                                          .usage = Usage::eDepthStencilAttachment,
                                          .aspect = ::vk::ImageAspectFlagBits::eDepth});
    const std::size_t pixels = std::size_t(spec.extent.width) * spec.extent.height;
    if (compute) {
        // Headless, the gamma pass writes the codes straight into host-visible memory; into a
        // caller's image they stay on the device and are copied in.
        codes = vk::createBuffer(context, pixels * 4,
                                 ::vk::BufferUsageFlagBits::eStorageBuffer |
                                     ::vk::BufferUsageFlagBits::eTransferSrc,
                                 caller ? vk::MemoryUse::Device : vk::MemoryUse::Readback);
        // The program may have been compiled ahead (LiveRenderer's worker).
        const GammaVariant variant = *gammaVariantOf(context, spec);
        gamma.emplace(context, *display, *codes, variant, spec.gammaValue,
                      &resources.gammaProgram(variant));
    } else if (readDisplay) {
        displayReadback =
            vk::createBuffer(context, pixels * vk::bytesPerTexel(formats.display),
                             ::vk::BufferUsageFlagBits::eTransferDst, vk::MemoryUse::Readback);
    }
    if (formats.linear && !linearReadback)
        linearReadback = std::make_shared<vk::Buffer>(createLinearReadback(context, spec.extent));

    // Every owned image starts where a frame leaves it, so that each frame's first barrier
    // orders it after the previous frame's use, whichever frame that was.
    vk::submitAndWait(context, [&](const ::vk::raii::CommandBuffer& cmd) {
        if (display) vk::imageBarrier(cmd, *display->image, vk::ImageState::Undefined, displayRest);
        if (linear)
            vk::imageBarrier(cmd, *linear->image, vk::ImageState::Undefined,
                             vk::ImageState::TransferSrc);
        if (depth)
            vk::imageBarrier(cmd, *depth->image, vk::ImageState::Undefined,
                             vk::ImageState::DepthAttachment, ::vk::ImageAspectFlagBits::eDepth);
    });
}

void FrameTargets::clearTo(const scene::Scene& scene) {
    displayClear = displayClearValue(scene, spec.gamma, spec.transfer, spec.gammaValue);
    linearClear = linearClearValue(scene);
}

} // namespace halfway::render
