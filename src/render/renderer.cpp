// The frame: clear, forward pass, readback copies, timestamps between the passes.
#include "render/renderer.h"

#include <chrono>
#include <cstring>

#include "base/error.h"
#include "render/gamma_pass.h"
#include "shading.h"
#include "vk/commands.h"
#include "vk/resources.h"

namespace halfway::render {
namespace {

using Clock = std::chrono::steady_clock;

// Timestamp slots: the frame's first, after the scene pass, after the gamma pass (compute
// only), after the readback copies.
enum Stamp : std::uint32_t { kStampStart, kStampScene, kStampGamma, kStampReadback, kStampCount };

std::int32_t transferConstant(scene::Transfer t) {
    return t == scene::Transfer::Power ? shading::kTransferPower : shading::kTransferSrgb;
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
    return ::vk::ClearColorValue(value);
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
    vk::Image display;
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
    : context_(context), settings_(settings),
      gpuScene_(buildGpuScene(scene, settings.width, settings.height, settings.output.gammaValue)) {
    using Usage = ::vk::ImageUsageFlagBits;
    const ::vk::Extent2D extent{std::uint32_t(settings.width), std::uint32_t(settings.height)};
    ForwardTargets formats{.display = displayFormat(settings.output),
                           .linear = settings.readLinear,
                           // Overlap needs a depth test only where two quads can be seen.
                           .depth = gpuScene_.visible.size() > 1};
    ForwardOptions options{.attenuation = attenuationConstant(scene.attenuation),
                           .encode = settings.output.gamma == scene::GammaMode::Shader
                                         ? shading::kEncodeShader
                                         : shading::kEncodeNone,
                           .transfer = transferConstant(settings.output.transfer)};
    TextureSet textures(context, scene, gpuScene_.visible, settings.output.textureDecode);
    ForwardPass forward(context, scene, gpuScene_, textures, formats, options);
    const bool compute = settings.output.gamma == scene::GammaMode::Compute;
    vk::Image display =
        vk::createImage(context, {.format = formats.display,
                                  .extent = extent,
                                  .usage = Usage::eColorAttachment |
                                           (compute ? Usage::eSampled : Usage::eTransferSrc)});
    targets_.reset(
        new Targets{std::move(textures), std::move(forward), formats, std::move(display)});
    Targets& t = *targets_;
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
        t.displayReadback =
            vk::createBuffer(context, pixels * 4, ::vk::BufferUsageFlagBits::eStorageBuffer,
                             vk::MemoryUse::Readback);
    else if (settings.readDisplay)
        t.displayReadback =
            vk::createBuffer(context, pixels * vk::bytesPerTexel(formats.display),
                             ::vk::BufferUsageFlagBits::eTransferDst, vk::MemoryUse::Readback);
    if (compute)
        t.gamma.emplace(context, t.display, *t.displayReadback,
                        GammaVariant{.transfer = transferConstant(settings.output.transfer)},
                        float(settings.output.gammaValue));
    if (settings.readLinear)
        t.linearReadback =
            vk::createBuffer(context, pixels * vk::bytesPerTexel(kLinearFormat),
                             ::vk::BufferUsageFlagBits::eTransferDst, vk::MemoryUse::Readback);
    t.timestamps = context.device.createQueryPool(
        {.queryType = ::vk::QueryType::eTimestamp, .queryCount = kStampCount});
    t.commands = context.device.allocateCommandBuffers({.commandPool = *context.commandPool,
                                                        .level = ::vk::CommandBufferLevel::ePrimary,
                                                        .commandBufferCount = 1});
    t.fence = context.device.createFence({});

    // The frame is the same every time: record it once.
    const auto& cmd = t.commands.front();
    cmd.begin({});
    cmd.resetQueryPool(*t.timestamps, 0, kStampCount);
    cmd.writeTimestamp2(::vk::PipelineStageFlagBits2::eTopOfPipe, *t.timestamps, kStampStart);
    vk::imageBarrier(cmd, *t.display.image, vk::ImageState::Undefined,
                     vk::ImageState::ColorAttachment);
    if (t.linear)
        vk::imageBarrier(cmd, *t.linear->image, vk::ImageState::Undefined,
                         vk::ImageState::ColorAttachment);
    if (t.depth)
        vk::imageBarrier(cmd, *t.depth->image, vk::ImageState::Undefined,
                         vk::ImageState::DepthAttachment, ::vk::ImageAspectFlagBits::eDepth);
    std::vector<::vk::RenderingAttachmentInfo> colors = {
        {.imageView = *t.display.view,
         .imageLayout = ::vk::ImageLayout::eColorAttachmentOptimal,
         .loadOp = ::vk::AttachmentLoadOp::eClear,
         .storeOp = ::vk::AttachmentStoreOp::eStore,
         .clearValue = displayClear(scene, settings.output)}};
    if (t.linear)
        colors.push_back({.imageView = *t.linear->view,
                          .imageLayout = ::vk::ImageLayout::eColorAttachmentOptimal,
                          .loadOp = ::vk::AttachmentLoadOp::eClear,
                          .storeOp = ::vk::AttachmentStoreOp::eStore,
                          .clearValue = ::vk::ClearColorValue(std::array<float, 4>{
                              float(scene.background.r), float(scene.background.g),
                              float(scene.background.b), 1.0f})});
    ::vk::RenderingAttachmentInfo depthAttachment{
        .imageView = t.depth ? *t.depth->view : ::vk::ImageView{},
        .imageLayout = ::vk::ImageLayout::eDepthAttachmentOptimal,
        .loadOp = ::vk::AttachmentLoadOp::eClear,
        .storeOp = ::vk::AttachmentStoreOp::eDontCare,
        .clearValue = ::vk::ClearValue{
            .depthStencil = {.depth = 0.0f, .stencil = 0}}}; // reversed depth: 0 is farthest
    cmd.beginRendering({.renderArea = {.offset = {0, 0}, .extent = extent},
                        .layerCount = 1,
                        .colorAttachmentCount = std::uint32_t(colors.size()),
                        .pColorAttachments = colors.data(),
                        .pDepthAttachment = t.depth ? &depthAttachment : nullptr});
    t.forward.record(cmd, extent);
    cmd.endRendering();
    cmd.writeTimestamp2(::vk::PipelineStageFlagBits2::eColorAttachmentOutput, *t.timestamps,
                        kStampScene);

    // Copies, not blits: a blit would convert (and re-encode) the codes.
    auto copyOut = [&](const vk::Image& image, const vk::Buffer& buffer) {
        vk::imageBarrier(cmd, *image.image, vk::ImageState::ColorAttachment,
                         vk::ImageState::TransferSrc);
        ::vk::BufferImageCopy region{
            .imageSubresource = {.aspectMask = ::vk::ImageAspectFlagBits::eColor,
                                 .mipLevel = 0,
                                 .baseArrayLayer = 0,
                                 .layerCount = 1},
            .imageExtent = {extent.width, extent.height, 1}};
        cmd.copyImageToBuffer(*image.image, ::vk::ImageLayout::eTransferSrcOptimal, *buffer.buffer,
                              region);
    };
    if (t.gamma) {
        vk::imageBarrier(cmd, *t.display.image, vk::ImageState::ColorAttachment,
                         vk::ImageState::ComputeSampled);
        t.gamma->record(cmd);
        cmd.writeTimestamp2(::vk::PipelineStageFlagBits2::eComputeShader, *t.timestamps,
                            kStampGamma);
        vk::memoryBarrier(cmd, vk::MemoryState::ComputeWrite, vk::MemoryState::HostRead);
    } else if (t.displayReadback) {
        copyOut(t.display, *t.displayReadback);
    }
    if (t.linearReadback) copyOut(*t.linear, *t.linearReadback);
    cmd.writeTimestamp2(::vk::PipelineStageFlagBits2::eAllTransfer, *t.timestamps, kStampReadback);
    vk::memoryBarrier(cmd, vk::MemoryState::TransferWrite, vk::MemoryState::HostRead);
    cmd.end();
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
        auto ms = [&](Stamp a, Stamp b) { return double(stamps[b] - stamps[a]) * period; };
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
    if (t.linearReadback) {
        out.linear = {w, h, std::vector<float>(std::size_t(w) * h * 4)};
        std::memcpy(out.linear.rgba.data(), t.linearReadback->mapped,
                    out.linear.rgba.size() * sizeof(float));
    }
    return out;
}

std::vector<std::string> Renderer::describe() const {
    const Targets& t = *targets_;
    std::vector<std::string> lines = t.forward.describe();
    auto size = std::to_string(settings_.width) + "x" + std::to_string(settings_.height);
    lines.push_back("image display: " + ::vk::to_string(t.formats.display) + " " + size);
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
