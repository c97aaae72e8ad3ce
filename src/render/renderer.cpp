// The frame: clear, forward pass, readback copies, timestamps between the passes.
#include "render/renderer.h"

#include <chrono>
#include <cstring>

#include "base/error.h"
#include "render/gamma_pass.h"
#include "shading/shading_constants.h"
#include "vk/commands.h"
#include "vk/resources.h"

namespace halfway::render {
namespace {

using Clock = std::chrono::steady_clock;

// Timestamp slots: the frame's first, after the scene pass, after the gamma pass (compute
// only), after the readback copies.
enum Stamp : std::uint32_t { kStampStart, kStampScene, kStampGamma, kStampReadback, kStampCount };

std::int32_t transferConstant(scene::Transfer t) {
    return shading::transferConstant(t);
}

std::int32_t attenuationConstant(scene::Attenuation a) {
    switch (a) {
    case scene::Attenuation::None:
        return shading::kAttenuationNone;
    case scene::Attenuation::Inverse:
        return shading::kAttenuationInverse;
    case scene::Attenuation::InverseSquare:
        break;
    }
    return shading::kAttenuationInverseSquare;
}

// The clear value of the display attachment: the background as the attachment stores it.
::vk::ClearColorValue displayClear(const scene::Scene& scene, const scene::ResolvedOutput& output) {
    std::array<float, 4> value{0, 0, 0, 1};
    for (int c = 0; c < 3; ++c) {
        double x = scene.background[c];
        if (output.gamma == scene::GammaMode::Shader)
            x = shading::encodeTransfer(transferConstant(output.transfer), x, output.gammaValue);
        value[c] = float(x);
    }
    return ::vk::ClearColorValue{.float32 = value};
}

} // namespace

::vk::Format displayFormat(const scene::ResolvedOutput& output) {
    switch (output.gamma) {
    case scene::GammaMode::Srgb:
        return ::vk::Format::eR8G8B8A8Srgb;
    case scene::GammaMode::Off:
    case scene::GammaMode::Shader:
        return ::vk::Format::eR8G8B8A8Unorm;
    case scene::GammaMode::Compute:
        break;
    }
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

// Everything the frame owns on the device. Members in creation order; destruction bottom-up.
struct Renderer::Targets {
    TextureSet textures;
    ForwardPass forward;
    ForwardTargets formats;
    ::vk::ClearColorValue displayClear;
    ::vk::ClearColorValue linearClear;
    // The forward pass's location 0 when it is not the caller's target: the headless display
    // image, or compute's linear intermediate.
    std::optional<vk::Image> display;
    vk::ImageState displayRest = vk::ImageState::ColorAttachment; // where a frame leaves it
    std::optional<vk::Image> linear;
    std::optional<vk::Image> depth;
    std::optional<vk::Buffer> displayReadback; // copied into, or written by the gamma pass
    std::optional<vk::Buffer> linearReadback;
    std::optional<GammaPass> gamma;
    ::vk::raii::QueryPool timestamps{nullptr};
    std::vector<::vk::raii::CommandBuffer> commands;
    ::vk::raii::Fence fence{nullptr};
};

Renderer::Renderer(const vk::Context& context, const scene::Scene& scene,
                   const RenderSettings& settings)
    : context_(context), settings_(settings), scene_(scene),
      gpuScene_(buildGpuScene(scene, settings.width, settings.height)) {
    using Usage = ::vk::ImageUsageFlagBits;
    const ::vk::Extent2D extent{std::uint32_t(settings.width), std::uint32_t(settings.height)};
    const bool compute = settings.output.gamma == scene::GammaMode::Compute;
    const bool external = settings.targetFormat != ::vk::Format::eUndefined;
    if (external) {
        // Encoding twice (or never) would be silent: refuse a target of the wrong kind.
        const bool srgbTarget = settings.targetFormat == ::vk::Format::eB8G8R8A8Srgb ||
                                settings.targetFormat == ::vk::Format::eR8G8B8A8Srgb;
        if (srgbTarget != (settings.output.gamma == scene::GammaMode::Srgb))
            throwIo("render target " + ::vk::to_string(settings.targetFormat) +
                    " does not suit --gamma " + std::string(scene::name(settings.output.gamma)));
    }
    ForwardTargets formats{.display = external && !compute ? settings.targetFormat
                                                           : displayFormat(settings.output),
                           .linear = settings.readLinear,
                           // Overlap needs a depth test only where two quads can be seen
                           // (with a camera that moves, where the scene has two); the uber
                           // baseline, like LearnOpenGL, always has one.
                           .depth = settings.uber || gpuScene_.visible.size() > 1 ||
                                    (external && scene.objects.size() > 1)};
    ForwardOptions options{.attenuation = attenuationConstant(scene.attenuation),
                           .encode = settings.output.gamma == scene::GammaMode::Shader
                                         ? shading::kEncodeShader
                                         : shading::kEncodeNone,
                           .transfer = transferConstant(settings.output.transfer),
                           .minLightDistance = scene.minLightDistance,
                           .gammaValue = settings.output.gammaValue,
                           .uber = settings.uber,
                           .everyObject = external,
                           .framesInFlight = settings.framesInFlight};
    std::vector<int> drawable = gpuScene_.visible;
    if (external) { // a moving camera may show any object
        drawable.resize(scene.objects.size());
        for (std::size_t k = 0; k < drawable.size(); ++k)
            drawable[k] = int(k);
    }
    TextureSet textures(context, scene, drawable, settings.output.textureDecode);
    ForwardPass forward(context, scene, gpuScene_, textures, formats, options);
    targets_.reset(new Targets{
        std::move(textures), std::move(forward), formats, displayClear(scene, settings.output),
        ::vk::ClearColorValue{.float32 = {{float(scene.background.r), float(scene.background.g),
                                           float(scene.background.b), 1.0f}}}});
    Targets& t = *targets_;
    if (!external || compute) {
        t.display =
            vk::createImage(context, {.format = formats.display,
                                      .extent = extent,
                                      .usage = Usage::eColorAttachment |
                                               (compute ? Usage::eSampled : Usage::eTransferSrc)});
        t.displayRest = compute                ? vk::ImageState::ComputeSampled
                        : settings.readDisplay ? vk::ImageState::TransferSrc
                                               : vk::ImageState::ColorAttachment;
    }
    if (formats.linear)
        t.linear =
            vk::createImage(context, {.format = kLinearFormat,
                                      .extent = extent,
                                      .usage = Usage::eColorAttachment | Usage::eTransferSrc});
    if (formats.depth)
        t.depth = vk::createImage(context, {.format = kDepthFormat,
                                            .extent = extent,
                                            .usage = Usage::eDepthStencilAttachment,
                                            .aspect = ::vk::ImageAspectFlagBits::eDepth});
    const std::size_t pixels = std::size_t(settings.width) * settings.height;
    if (compute) // the gamma pass writes codes straight into host-visible memory
        t.displayReadback = vk::createBuffer(context, pixels * 4,
                                             ::vk::BufferUsageFlagBits::eStorageBuffer |
                                                 ::vk::BufferUsageFlagBits::eTransferSrc,
                                             vk::MemoryUse::Readback);
    else if (settings.readDisplay && !external)
        t.displayReadback =
            vk::createBuffer(context, pixels * vk::bytesPerTexel(formats.display),
                             ::vk::BufferUsageFlagBits::eTransferDst, vk::MemoryUse::Readback);
    if (compute) {
        // A B8G8R8A8 target receives the codes by a plain copy: the shader writes them in its
        // byte order.
        const bool bgra = settings.targetFormat == ::vk::Format::eB8G8R8A8Unorm;
        t.gamma.emplace(context, *t.display, *t.displayReadback,
                        GammaVariant{.transfer = transferConstant(settings.output.transfer),
                                     .bgra = bgra ? VK_TRUE : VK_FALSE},
                        float(settings.output.gammaValue));
    }
    if (settings.readLinear)
        t.linearReadback =
            vk::createBuffer(context, pixels * vk::bytesPerTexel(kLinearFormat),
                             ::vk::BufferUsageFlagBits::eTransferDst, vk::MemoryUse::Readback);
    t.timestamps = context.device.createQueryPool(
        {.queryType = ::vk::QueryType::eTimestamp, .queryCount = kStampCount});
    t.fence = context.device.createFence({});

    // Every owned image starts where a frame leaves it, so that each frame's first barrier
    // orders it after the previous frame's use, whichever frame that was.
    vk::submitAndWait(context, [&](const ::vk::raii::CommandBuffer& cmd) {
        if (t.display)
            vk::imageBarrier(cmd, *t.display->image, vk::ImageState::Undefined, t.displayRest);
        if (t.linear)
            vk::imageBarrier(cmd, *t.linear->image, vk::ImageState::Undefined,
                             vk::ImageState::TransferSrc);
        if (t.depth)
            vk::imageBarrier(cmd, *t.depth->image, vk::ImageState::Undefined,
                             vk::ImageState::DepthAttachment, ::vk::ImageAspectFlagBits::eDepth);
    });
    if (external) return;

    // The headless frame is the same every time: record it once.
    t.commands = context.device.allocateCommandBuffers({.commandPool = *context.commandPool,
                                                        .level = ::vk::CommandBufferLevel::ePrimary,
                                                        .commandBufferCount = 1});
    const auto& cmd = t.commands.front();
    cmd.begin({});
    recordFrame(cmd, nullptr, t.displayRest, true, 0);
    cmd.end();
}

void Renderer::record(const ::vk::raii::CommandBuffer& cmd, const ColorTarget& target,
                      vk::ImageState after, int slot) const {
    recordFrame(cmd, &target, after, false, slot);
}

void Renderer::setCamera(const scene::Camera& camera, int slot) {
    scene_.camera = camera;
    gpuScene_ = buildGpuScene(scene_, settings_.width, settings_.height);
    targets_->forward.update(slot, scene_, gpuScene_);
}

void Renderer::recordFrame(const ::vk::raii::CommandBuffer& cmd, const ColorTarget* target,
                           vk::ImageState after, bool stamps, int slot) const {
    const Targets& t = *targets_;
    const ::vk::Extent2D extent{std::uint32_t(settings_.width), std::uint32_t(settings_.height)};
    auto stamp = [&](::vk::PipelineStageFlagBits2 stage, Stamp slot) {
        if (stamps) cmd.writeTimestamp2(stage, *t.timestamps, slot);
    };
    if (stamps) cmd.resetQueryPool(*t.timestamps, 0, kStampCount);
    stamp(::vk::PipelineStageFlagBits2::eTopOfPipe, kStampStart);
    const bool intoTarget = target && !t.gamma;
    const ::vk::Image sceneImage = intoTarget ? target->image : *t.display->image;
    // Only a target's given columns are drawn and copied: the other half of a split view is
    // another renderer's.
    const ::vk::Rect2D area =
        target && target->x1 > 0
            ? ::vk::Rect2D{.offset = {target->x0, 0},
                           .extent = {std::uint32_t(target->x1 - target->x0), extent.height}}
            : ::vk::Rect2D{.offset = {0, 0}, .extent = extent};
    vk::imageBarrier(cmd, sceneImage, intoTarget ? target->before : t.displayRest,
                     vk::ImageState::ColorAttachment);
    if (t.linear)
        vk::imageBarrier(cmd, *t.linear->image, vk::ImageState::TransferSrc,
                         vk::ImageState::ColorAttachment);
    if (t.depth)
        vk::imageBarrier(cmd, *t.depth->image, vk::ImageState::DepthAttachment,
                         vk::ImageState::DepthAttachment, ::vk::ImageAspectFlagBits::eDepth);
    std::vector<::vk::RenderingAttachmentInfo> colors = {
        {.imageView = intoTarget ? target->view : *t.display->view,
         .imageLayout = ::vk::ImageLayout::eColorAttachmentOptimal,
         .loadOp = ::vk::AttachmentLoadOp::eClear,
         .storeOp = ::vk::AttachmentStoreOp::eStore,
         .clearValue = {.color = t.displayClear}}};
    if (t.linear)
        colors.push_back({.imageView = *t.linear->view,
                          .imageLayout = ::vk::ImageLayout::eColorAttachmentOptimal,
                          .loadOp = ::vk::AttachmentLoadOp::eClear,
                          .storeOp = ::vk::AttachmentStoreOp::eStore,
                          .clearValue = {.color = t.linearClear}});
    ::vk::RenderingAttachmentInfo depthAttachment{
        .imageView = t.depth ? *t.depth->view : ::vk::ImageView{},
        .imageLayout = ::vk::ImageLayout::eDepthAttachmentOptimal,
        .loadOp = ::vk::AttachmentLoadOp::eClear,
        .storeOp = ::vk::AttachmentStoreOp::eDontCare,
        .clearValue = ::vk::ClearValue{
            .depthStencil = {.depth = 0.0f, .stencil = 0}}}; // reversed depth: 0 is farthest
    cmd.beginRendering({.renderArea = area,
                        .layerCount = 1,
                        .colorAttachmentCount = std::uint32_t(colors.size()),
                        .pColorAttachments = colors.data(),
                        .pDepthAttachment = t.depth ? &depthAttachment : nullptr});
    t.forward.record(cmd, extent, slot, &area);
    cmd.endRendering();
    stamp(::vk::PipelineStageFlagBits2::eColorAttachmentOutput, kStampScene);

    const ::vk::ImageSubresourceLayers color{.aspectMask = ::vk::ImageAspectFlagBits::eColor,
                                             .mipLevel = 0,
                                             .baseArrayLayer = 0,
                                             .layerCount = 1};
    const ::vk::BufferImageCopy region{.imageSubresource = color,
                                       .imageExtent = {extent.width, extent.height, 1}};
    // Copies, not blits: a blit would convert (and re-encode) the codes.
    auto copyOut = [&](const vk::Image& image, const vk::Buffer& buffer) {
        vk::imageBarrier(cmd, *image.image, vk::ImageState::ColorAttachment,
                         vk::ImageState::TransferSrc);
        cmd.copyImageToBuffer(*image.image, ::vk::ImageLayout::eTransferSrcOptimal, *buffer.buffer,
                              region);
    };
    if (t.gamma) {
        vk::imageBarrier(cmd, *t.display->image, vk::ImageState::ColorAttachment,
                         vk::ImageState::ComputeSampled);
        // The previous frame's copy out of the codes must be done before they are rewritten.
        vk::memoryBarrier(cmd, vk::MemoryState::TransferRead, vk::MemoryState::ComputeWrite);
        t.gamma->record(cmd);
        stamp(::vk::PipelineStageFlagBits2::eComputeShader, kStampGamma);
        if (target) {
            vk::memoryBarrier(cmd, vk::MemoryState::ComputeWrite, vk::MemoryState::TransferRead);
            vk::imageBarrier(cmd, target->image, target->before, vk::ImageState::TransferDst);
            const ::vk::BufferImageCopy columns{
                .bufferOffset = ::vk::DeviceSize(area.offset.x) * 4,
                .bufferRowLength = extent.width,
                .imageSubresource = color,
                .imageOffset = {area.offset.x, 0, 0},
                .imageExtent = {area.extent.width, extent.height, 1}};
            cmd.copyBufferToImage(*t.displayReadback->buffer, target->image,
                                  ::vk::ImageLayout::eTransferDstOptimal, columns);
            vk::imageBarrier(cmd, target->image, vk::ImageState::TransferDst, after);
        } else {
            vk::memoryBarrier(cmd, vk::MemoryState::ComputeWrite, vk::MemoryState::HostRead);
        }
    } else if (target) {
        vk::imageBarrier(cmd, target->image, vk::ImageState::ColorAttachment, after);
    } else if (t.displayReadback) {
        copyOut(*t.display, *t.displayReadback);
    }
    if (t.linearReadback) copyOut(*t.linear, *t.linearReadback);
    stamp(::vk::PipelineStageFlagBits2::eAllTransfer, kStampReadback);
    vk::memoryBarrier(cmd, vk::MemoryState::TransferWrite, vk::MemoryState::HostRead);
}

image::ImageF Renderer::linear() const {
    const Targets& t = *targets_;
    const int w = settings_.width, h = settings_.height;
    image::ImageF out{w, h, std::vector<float>(std::size_t(w) * h * 4)};
    if (t.linearReadback)
        std::memcpy(out.rgba.data(), t.linearReadback->mapped, out.rgba.size() * sizeof(float));
    return out;
}

Renderer::~Renderer() = default;

RenderOutput Renderer::render(int frames) {
    Targets& t = *targets_;
    RenderOutput out;
    const double period = context_.properties.limits.timestampPeriod * 1e-6; // ns → ms
    ::vk::CommandBufferSubmitInfo cmdInfo{.commandBuffer = *t.commands.front()};
    for (int frame = 0; frame <= frames; ++frame) {
        context_.device.resetFences(*t.fence);
        auto start = Clock::now();
        context_.queue.submit2(
            ::vk::SubmitInfo2{.commandBufferInfoCount = 1, .pCommandBufferInfos = &cmdInfo},
            *t.fence);
        if (context_.device.waitForFences(*t.fence, true, UINT64_MAX) != ::vk::Result::eSuccess)
            throwIo("vkWaitForFences: the frame did not finish");
        double wall = std::chrono::duration<double, std::milli>(Clock::now() - start).count();
        auto [result, stamps] = t.timestamps.getResults<std::uint64_t>(
            0, kStampCount, kStampCount * sizeof(std::uint64_t), sizeof(std::uint64_t),
            ::vk::QueryResultFlagBits::e64 | ::vk::QueryResultFlagBits::eWait);
        if (frame == 0) continue; // warm-up: lavapipe compiles shaders at first use
        // Clang 14 lambdas cannot capture a structured binding (C++20 allows it).
        const auto& values = stamps;
        auto ms = [&](Stamp a, Stamp b) { return double(values[b] - values[a]) * period; };
        const Stamp lastPass = t.gamma ? kStampGamma : kStampScene;
        const bool copies = (t.displayReadback && !t.gamma) || t.linearReadback;
        out.times.wall.push_back(wall);
        out.times.scene.push_back(ms(kStampStart, kStampScene));
        if (t.gamma) out.times.gamma.push_back(ms(kStampScene, kStampGamma));
        out.times.gpu.push_back(ms(kStampStart, lastPass));
        if (copies) out.times.readback.push_back(ms(lastPass, kStampReadback));
    }
    const int w = settings_.width, h = settings_.height;
    if (t.displayReadback && settings_.readDisplay) {
        out.display = {w, h, std::vector<std::uint8_t>(std::size_t(w) * h * 4)};
        std::memcpy(out.display.rgba.data(), t.displayReadback->mapped, out.display.rgba.size());
    }
    if (t.linearReadback) out.linear = linear();
    return out;
}

std::vector<std::string> Renderer::describe() const {
    const Targets& t = *targets_;
    std::vector<std::string> lines = t.forward.describe();
    auto size = std::to_string(settings_.width) + "x" + std::to_string(settings_.height);
    lines.push_back(std::string(t.display ? "image display: " : "target display: ") +
                    ::vk::to_string(t.formats.display) + " " + size);
    if (t.linear)
        lines.push_back("image linear radiance: " + ::vk::to_string(kLinearFormat) + " " + size);
    lines.push_back(t.depth ? "image depth: " + ::vk::to_string(kDepthFormat) + " " + size
                            : "image depth: none (no two visible quads can overlap)");
    for (const auto& texture : t.textures.textures())
        lines.push_back("texture: " + texture.label + ", " +
                        std::to_string(texture.image.desc.mipLevels) + " mip levels");
    lines.push_back("samplers: " + std::to_string(t.textures.samplerCount()));
    lines.push_back(std::string("pass scene: ") + std::to_string(gpuScene_.visible.size()) +
                    " draws");
    if (t.gamma) lines.push_back(t.gamma->describe());
    if ((t.displayReadback && !t.gamma) || t.linearReadback)
        lines.push_back("pass readback: copy to host");
    return lines;
}

} // namespace halfway::render
