// The frame over the three lifetimes: targets, recording (clear, forward pass, gamma pass,
// readback copies, timestamps), and the headless and live renderers.
#include "render/renderer.h"

#include <algorithm>
#include <cassert>
#include <chrono>
#include <cstring>

#include "base/error.h"
#include "base/memory.h"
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

namespace {

// The forward pass's options for a scene and output.
ForwardOptions forwardOptions(const scene::Scene& scene, const scene::ResolvedOutput& output,
                              scene::ShaderKind shader) {
    return {.attenuation = attenuationConstant(scene.attenuation),
            .encode = shading::encodeConstant(output.gamma),
            .transfer = transferConstant(output.transfer),
            .view = shading::viewConstant(output.view),
            .minLightDistance = scene.minLightDistance,
            .gammaValue = output.gammaValue,
            .shader = shader};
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

// The linear intermediate's clear: the background's radiance.
::vk::ClearColorValue linearClearValue(const scene::Scene& scene) {
    return {.float32 = {{float(scene.background.r), float(scene.background.g),
                         float(scene.background.b), 1.0f}}};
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

image::ImageF readLinear(const FrameTargets& t) {
    const int w = int(t.spec.extent.width), h = int(t.spec.extent.height);
    const std::size_t floats = std::size_t(w) * h * 4;
    image::ImageF out{w, h,
                      allocating("a " + pixelsText(w, h) + " float image (read back)", floats * 4,
                                 [&] { return std::vector<float>(floats); })};
    if (t.linearReadback)
        std::memcpy(out.rgba.data(), t.linearReadback->mapped, out.rgba.size() * sizeof(float));
    return out;
}

} // namespace

FrameTargets::FrameTargets(const vk::Context& context, SceneResources& resources,
                           const scene::Scene& scene, const TargetSpec& spec)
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
    if (formats.linear)
        linear = vk::createImage(context, {.format = kLinearFormat,
                                           .extent = spec.extent,
                                           .usage = Usage::eColorAttachment | Usage::eTransferSrc});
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
    if (formats.linear)
        linearReadback =
            vk::createBuffer(context, pixels * vk::bytesPerTexel(kLinearFormat),
                             ::vk::BufferUsageFlagBits::eTransferDst, vk::MemoryUse::Readback);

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

namespace {

// A caller's image as one frame ends in it (CallerImage): drawn, or compute's codes copied in,
// from its `before` state, and left in `after`.
struct CallerFrame {
    const ColorTarget& target;
    vk::ImageState after;
};
// Where one recorded frame ends, as its targets' destination says.
using FrameEnd = std::variant<OwnImage, CallerFrame>;

// The columns a frame draws: a caller's [x0, x1) (a split view's half: the other half is
// another renderer's), or the whole extent.
::vk::Rect2D drawnArea(const FrameEnd& end, ::vk::Extent2D extent) {
    const CallerFrame* caller = std::get_if<CallerFrame>(&end);
    if (caller && caller->target.x1 > 0)
        return {.offset = {caller->target.x0, 0},
                .extent = {std::uint32_t(caller->target.x1 - caller->target.x0), extent.height}};
    return {.offset = {0, 0}, .extent = extent};
}

// The forward pass's location 0: the caller's image when no gamma pass comes between, else the
// targets' own display image.
ColorTarget displayAttachment(const FrameTargets& t, const FrameEnd& end) {
    const CallerFrame* caller = std::get_if<CallerFrame>(&end);
    if (caller && !t.gamma) return caller->target;
    return {.image = *t.display->image, .view = *t.display->view, .before = t.displayRest};
}

// The forward pass: the attachments made ready, cleared and drawn.
void recordForward(const ::vk::raii::CommandBuffer& cmd, const FrameTargets& t,
                   const ForwardPass& pass, const FrameInputs& inputs, int slot,
                   const ColorTarget& display, const ::vk::Rect2D& area) {
    vk::imageBarrier(cmd, display.image, display.before, vk::ImageState::ColorAttachment);
    if (t.linear)
        vk::imageBarrier(cmd, *t.linear->image, vk::ImageState::TransferSrc,
                         vk::ImageState::ColorAttachment);
    if (t.depth)
        vk::imageBarrier(cmd, *t.depth->image, vk::ImageState::DepthAttachment,
                         vk::ImageState::DepthAttachment, ::vk::ImageAspectFlagBits::eDepth);
    std::vector<::vk::RenderingAttachmentInfo> colors = {
        {.imageView = display.view,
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
    const ::vk::RenderingAttachmentInfo depth{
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
                        .pDepthAttachment = t.depth ? &depth : nullptr});
    pass.record(cmd, inputs, slot, t.spec.extent, &area);
    cmd.endRendering();
}

// Compute's gamma pass: the intermediate encoded into the codes buffer.
void recordEncode(const ::vk::raii::CommandBuffer& cmd, const FrameTargets& t) {
    vk::imageBarrier(cmd, *t.display->image, vk::ImageState::ColorAttachment,
                     vk::ImageState::ComputeSampled);
    // The previous frame's copy out of the codes must be done before they are rewritten.
    vk::memoryBarrier(cmd, vk::MemoryState::TransferRead, vk::MemoryState::ComputeWrite);
    t.gamma->record(cmd);
}

constexpr ::vk::ImageSubresourceLayers kColorLayer{.aspectMask = ::vk::ImageAspectFlagBits::eColor,
                                                   .mipLevel = 0,
                                                   .baseArrayLayer = 0,
                                                   .layerCount = 1};

// An image drawn as a colour attachment copied whole into a host-visible buffer. Copies, not
// blits: a blit would convert (and re-encode) the codes.
void copyOut(const ::vk::raii::CommandBuffer& cmd, const vk::Image& image, const vk::Buffer& buffer,
             ::vk::Extent2D extent) {
    vk::imageBarrier(cmd, *image.image, vk::ImageState::ColorAttachment,
                     vk::ImageState::TransferSrc);
    cmd.copyImageToBuffer(*image.image, ::vk::ImageLayout::eTransferSrcOptimal, *buffer.buffer,
                          ::vk::BufferImageCopy{.imageSubresource = kColorLayer,
                                                .imageExtent = {extent.width, extent.height, 1}});
}

// The frame's results where they go: into the caller's image (compute's codes copied into its
// columns, or the image drawn left in `after`), or headless to the host (compute's codes are
// there already, the display image is copied); the radiance to the host when kept.
void recordDeliver(const ::vk::raii::CommandBuffer& cmd, const FrameTargets& t, const FrameEnd& end,
                   const ::vk::Rect2D& area) {
    const ::vk::Extent2D extent = t.spec.extent;
    if (const CallerFrame* caller = std::get_if<CallerFrame>(&end)) {
        const ColorTarget& target = caller->target;
        if (t.gamma) {
            vk::memoryBarrier(cmd, vk::MemoryState::ComputeWrite, vk::MemoryState::TransferRead);
            vk::imageBarrier(cmd, target.image, target.before, vk::ImageState::TransferDst);
            const ::vk::BufferImageCopy columns{
                .bufferOffset = ::vk::DeviceSize(area.offset.x) * 4,
                .bufferRowLength = extent.width,
                .imageSubresource = kColorLayer,
                .imageOffset = {area.offset.x, 0, 0},
                .imageExtent = {area.extent.width, extent.height, 1}};
            cmd.copyBufferToImage(*t.codes->buffer, target.image,
                                  ::vk::ImageLayout::eTransferDstOptimal, columns);
            vk::imageBarrier(cmd, target.image, vk::ImageState::TransferDst, caller->after);
        } else {
            vk::imageBarrier(cmd, target.image, vk::ImageState::ColorAttachment, caller->after);
        }
    } else if (t.gamma) {
        vk::memoryBarrier(cmd, vk::MemoryState::ComputeWrite, vk::MemoryState::HostRead);
    } else if (t.displayReadback) {
        copyOut(cmd, *t.display, *t.displayReadback, extent);
    }
    if (t.linearReadback) copyOut(cmd, *t.linear, *t.linearReadback, extent);
}

// Where a frame writes its timestamps: kStampCount queries of `pool` from `first`; no pool: none.
struct FrameStamps {
    const ::vk::raii::QueryPool* pool = nullptr;
    std::uint32_t first = 0;
    // Where the frame copies its stamps (at byte first * 8), so that they are read from memory:
    // lavapipe's vkGetQueryPoolResults waits for the whole device, the next frame included.
    const vk::Buffer* copies = nullptr;
};

// One frame: the forward pass, compute's gamma pass, and the results where `end` says (the
// targets' destination); the timestamps of Stamp where `stamps` says.
void recordFrame(const ::vk::raii::CommandBuffer& cmd, const FrameTargets& t,
                 const ForwardPass& pass, const FrameInputs& inputs, int slot, const FrameEnd& end,
                 const FrameStamps& stamps) {
    assert(end.index() == t.spec.destination.index());
    auto stamp = [&](::vk::PipelineStageFlagBits2 stage, Stamp point) {
        if (stamps.pool) cmd.writeTimestamp2(stage, **stamps.pool, stamps.first + point);
    };
    if (stamps.pool) cmd.resetQueryPool(**stamps.pool, stamps.first, kStampCount);
    stamp(::vk::PipelineStageFlagBits2::eTopOfPipe, kStampStart);
    const ::vk::Rect2D area = drawnArea(end, t.spec.extent);
    recordForward(cmd, t, pass, inputs, slot, displayAttachment(t, end), area);
    stamp(::vk::PipelineStageFlagBits2::eColorAttachmentOutput, kStampScene);
    if (t.gamma) {
        recordEncode(cmd, t);
        stamp(::vk::PipelineStageFlagBits2::eComputeShader, kStampGamma);
    }
    recordDeliver(cmd, t, end, area);
    stamp(::vk::PipelineStageFlagBits2::eAllTransfer, kStampReadback);
    if (stamps.pool && stamps.copies) {
        // Only the stamps written: the gamma pass's is not without one.
        auto copy = [&](Stamp from, std::uint32_t count) {
            cmd.copyQueryPoolResults(
                **stamps.pool, stamps.first + from, count, *stamps.copies->buffer,
                (stamps.first + from) * sizeof(std::uint64_t), sizeof(std::uint64_t),
                ::vk::QueryResultFlagBits::e64 | ::vk::QueryResultFlagBits::eWait);
        };
        copy(kStampStart, t.gamma ? 3 : 2);
        copy(kStampReadback, 1);
    }
    vk::memoryBarrier(cmd, vk::MemoryState::TransferWrite, vk::MemoryState::HostRead);
}

} // namespace

Renderer::Renderer(const vk::Context& context, const scene::Scene& scene,
                   const RenderSettings& settings, ModuleSource modules)
    // Resources of its own: only the objects this camera and size show are drawable.
    : Renderer(context,
               std::make_shared<SceneResources>(
                   context, scene, buildGpuScene(scene, settings.width, settings.height).visible,
                   std::move(modules)),
               scene, settings) {}

Renderer::Renderer(const vk::Context& context, std::shared_ptr<SceneResources> resources,
                   const scene::Scene& scene, const RenderSettings& settings)
    : context_(context), settings_(settings), scene_(scene),
      gpuScene_(buildGpuScene(scene, settings.width, settings.height)),
      resources_(std::move(resources)) {
    if (!resources_->serves(scene, gpuScene_.visible))
        throw std::logic_error("renderer: the scene resources were built for another scene");
    const ::vk::Extent2D extent{std::uint32_t(settings.width), std::uint32_t(settings.height)};
    const ForwardShading& shading = forwardShading(settings.shader);
    const ForwardTargets formats{.display = displayFormat(settings.output),
                                 .linear = settings.readLinear,
                                 .depth = shading.needsDepth(gpuScene_.visible.size())};
    pass_.emplace(*resources_, scene, formats,
                  forwardOptions(scene, settings.output, settings.shader),
                  settings.output.textureDecode);
    inputs_.emplace(context, resources_->layouts(shading), scene.objects.size(), shading, 1);
    pass_->update(*inputs_, 0, scene_, gpuScene_);
    targets_.emplace(context, *resources_, scene,
                     targetSpec(settings.output, extent, formats,
                                OwnImage{.readDisplay = settings.readDisplay}));
    timestamps_ = context.device.createQueryPool(
        {.queryType = ::vk::QueryType::eTimestamp, .queryCount = kStampCount});
    fence_ = context.device.createFence({});

    // The headless frame is the same every time: record it once.
    commands_ = context.device.allocateCommandBuffers({.commandPool = *context.commandPool,
                                                       .level = ::vk::CommandBufferLevel::ePrimary,
                                                       .commandBufferCount = 1});
    const auto& cmd = commands_.front();
    cmd.begin({});
    recordFrame(cmd, *targets_, *pass_, *inputs_, 0, std::get<OwnImage>(targets_->spec.destination),
                {.pool = &timestamps_});
    cmd.end();
}

Renderer::~Renderer() = default;

RenderOutput Renderer::render(int frames) {
    const FrameTargets& t = *targets_;
    RenderOutput out;
    const double period = context_.properties.limits.timestampPeriod * 1e-6; // ns → ms
    ::vk::CommandBufferSubmitInfo cmdInfo{.commandBuffer = *commands_.front()};
    for (int frame = 0; frame <= frames; ++frame) {
        context_.device.resetFences(*fence_);
        auto start = Clock::now();
        context_.queue.submit2(
            ::vk::SubmitInfo2{.commandBufferInfoCount = 1, .pCommandBufferInfos = &cmdInfo},
            *fence_);
        if (context_.device.waitForFences(*fence_, true, UINT64_MAX) != ::vk::Result::eSuccess)
            throwIo("vkWaitForFences: the frame did not finish");
        double wall = std::chrono::duration<double, std::milli>(Clock::now() - start).count();
        auto [result, stamps] = timestamps_.getResults<std::uint64_t>(
            0, kStampCount, kStampCount * sizeof(std::uint64_t), sizeof(std::uint64_t),
            ::vk::QueryResultFlagBits::e64 | ::vk::QueryResultFlagBits::eWait);
        if (frame == 0) continue; // warm-up: lavapipe compiles shaders at first use
        // Clang 14 lambdas cannot capture a structured binding (C++20 allows it).
        const auto& values = stamps;
        auto ms = [&](Stamp a, Stamp b) { return double(values[b] - values[a]) * period; };
        const Stamp lastPass = t.gamma ? kStampGamma : kStampScene;
        const bool copies = t.displayReadback || t.linearReadback;
        out.times.wall.push_back(wall);
        out.times.scene.push_back(ms(kStampStart, kStampScene));
        if (t.gamma) out.times.gamma.push_back(ms(kStampScene, kStampGamma));
        out.times.gpu.push_back(ms(kStampStart, lastPass));
        if (copies) out.times.readback.push_back(ms(lastPass, kStampReadback));
    }
    const int w = settings_.width, h = settings_.height;
    const std::optional<vk::Buffer>& codes = t.gamma ? t.codes : t.displayReadback;
    if (codes && settings_.readDisplay) {
        const std::size_t bytes = std::size_t(w) * h * 4;
        out.display = {w, h,
                       allocating("a " + pixelsText(w, h) + " display image (read back)", bytes,
                                  [&] { return std::vector<std::uint8_t>(bytes); })};
        std::memcpy(out.display.rgba.data(), codes->mapped, out.display.rgba.size());
    }
    if (t.linearReadback) out.linear = readLinear(t);
    return out;
}

std::vector<std::string> Renderer::describe() const {
    const FrameTargets& t = *targets_;
    std::vector<std::string> lines = pass_->describe();
    auto size = std::to_string(settings_.width) + "x" + std::to_string(settings_.height);
    lines.push_back("image display: " + ::vk::to_string(t.spec.formats.display) + " " + size);
    if (t.linear)
        lines.push_back("image linear radiance: " + ::vk::to_string(kLinearFormat) + " " + size);
    lines.push_back(t.depth ? "image depth: " + ::vk::to_string(kDepthFormat) + " " + size
                            : "image depth: none (no two visible quads can overlap)");
    const TextureSet& textures = resources_->textures(settings_.output.textureDecode);
    for (const auto& source : textures.decodedSources())
        lines.push_back("texture decoded: " + source);
    for (const auto& texture : textures.textures())
        lines.push_back("texture: " + texture.label + ", " +
                        std::to_string(texture.image.desc.mipLevels) + " mip levels");
    lines.push_back("samplers: " + std::to_string(textures.samplerCount()));
    lines.push_back(std::string("pass scene: ") + std::to_string(gpuScene_.visible.size()) +
                    " draws");
    if (t.gamma) lines.push_back(t.gamma->describe());
    if (t.displayReadback || t.linearReadback) lines.push_back("pass readback: copy to host");
    return lines;
}

LiveRenderer::LiveRenderer(const vk::Context& context, const scene::Scene& sceneFile,
                           scene::ShaderKind shader, int framesInFlight, ModuleSource modules,
                           std::function<void(const std::string&)> log)
    // A camera that moves may show any object: all of them are drawable from the start, so
    // that turning the camera never uploads or compiles anything.
    : LiveRenderer(context,
                   std::make_shared<SceneResources>(
                       context, sceneFile, scene::allObjects(sceneFile), std::move(modules), log),
                   shader, framesInFlight) {
    log_ = std::move(log);
}

LiveRenderer::LiveRenderer(const vk::Context& context, std::shared_ptr<SceneResources> resources,
                           scene::ShaderKind shader, int framesInFlight)
    : context_(context), shading_(forwardShading(shader)), resources_(std::move(resources)),
      inputs_(context, resources_->layouts(shading_), resources_->objectCount(), shading_,
              framesInFlight),
      stamped_(std::size_t(inputs_.slots())) {
    const std::uint32_t validBits =
        context.physicalDevice.getQueueFamilyProperties()[context.queueFamily].timestampValidBits;
    if (validBits == 0) return; // the queue writes no timestamps: gpuTimes() has none
    stampMask_ = validBits >= 64 ? ~std::uint64_t(0) : (std::uint64_t(1) << validBits) - 1;
    timestamps_ = context.device.createQueryPool(
        {.queryType = ::vk::QueryType::eTimestamp,
         .queryCount = kStampCount * std::uint32_t(inputs_.slots())});
    stampCopies_ = vk::createBuffer(
        context, ::vk::DeviceSize(kStampCount) * inputs_.slots() * sizeof(std::uint64_t),
        ::vk::BufferUsageFlagBits::eTransferDst, vk::MemoryUse::Readback);
}

LiveRenderer::~LiveRenderer() = default;

namespace {

// A camera that moves may bring any two objects into view: depth as for all of them visible.
ForwardTargets liveFormats(const LiveSettings& settings, const ForwardShading& shading,
                           std::size_t objects) {
    const bool compute = scene::implies(settings.output.gamma).computePass;
    return {.display = compute ? displayFormat(settings.output) : settings.targetFormat,
            .linear = settings.readLinear,
            .depth = shading.needsDepth(objects)};
}

// The caller's format of the same layout for `gamma`: the sRGB one for srgb, else UNORM (as a
// swapchain is recreated for a key that switches between them).
::vk::Format siblingFormat(::vk::Format format, scene::GammaMode gamma) {
    const bool srgb = scene::implies(gamma).srgbAttachment;
    switch (format) {
    case ::vk::Format::eB8G8R8A8Srgb:
    case ::vk::Format::eB8G8R8A8Unorm:
        return srgb ? ::vk::Format::eB8G8R8A8Srgb : ::vk::Format::eB8G8R8A8Unorm;
    case ::vk::Format::eR8G8B8A8Srgb:
    case ::vk::Format::eR8G8B8A8Unorm:
        return srgb ? ::vk::Format::eR8G8B8A8Srgb : ::vk::Format::eR8G8B8A8Unorm;
    default:
        return format;
    }
}

} // namespace

std::vector<PipelineKey> LiveRenderer::keysOf(const Settings& settings) {
    ForwardOptions options = forwardOptions(settings.scene, settings.live.output, shading_.kind());
    options.runtimeExponent = settings.runtime;
    return ForwardPass::pipelineKeys(
        *resources_, settings.scene,
        liveFormats(settings.live, shading_, settings.scene.objects.size()), options,
        settings.live.output.textureDecode);
}

TargetSpec LiveRenderer::specOf(const Settings& settings) const {
    const LiveSettings& live = settings.live;
    return targetSpec(live.output, live.extent,
                      liveFormats(live, shading_, settings.scene.objects.size()),
                      CallerImage{.format = live.targetFormat});
}

// Whether every pipeline `settings` draws with (the gamma pass's too) is compiled; queues those
// that are not.
bool LiveRenderer::readyFor(const Settings& settings, SceneResources::Urgency urgency) {
    bool ready = true;
    for (const PipelineKey& key : keysOf(settings))
        ready = resources_->request(key, urgency) && ready;
    if (const auto gamma = gammaVariantOf(context_, specOf(settings)))
        ready = resources_->requestGamma(*gamma, urgency) && ready;
    return ready;
}

// Whether every pipeline `settings` draws with is compiled (queues nothing).
bool LiveRenderer::compiledFor(const Settings& settings) {
    const auto gamma = gammaVariantOf(context_, specOf(settings));
    return std::ranges::all_of(keysOf(settings),
                               [&](const PipelineKey& key) { return resources_->ready(key); }) &&
           (!gamma || resources_->ready(*gamma));
}

bool LiveRenderer::apply(const Settings& settings) {
    const LiveSettings& live = settings.live;
    const TargetSpec spec = specOf(settings);
    const ForwardTargets& formats = spec.formats;
    ForwardOptions options = forwardOptions(settings.scene, live.output, shading_.kind());
    options.runtimeExponent = settings.runtime;
    // Pipelines and textures come from the resources: only the first use of a variant or a
    // texture decode builds anything, and nothing they built is ever destroyed here. The
    // frames in flight keep pointing at the pipelines of the pass before, which stay.
    pass_.emplace(*resources_, settings.scene, formats, options, live.output.textureDecode);
    drawn_ = settings;
    if (targets_ && targets_->spec == spec) return false;
    const auto spare = std::ranges::find_if(
        spares_, [&](const std::unique_ptr<FrameTargets>& t) { return t->spec == spec; });
    if (spare != spares_.end()) {
        // Built ahead (buildSpare()): the frames in flight keep the targets before, which are
        // kept as a spare, so that the key back finds them too.
        std::swap(targets_, *spare);
        targets_->clearTo(settings.scene);
        return true;
    }
    // The frames in flight still use the old targets.
    context_.device.waitIdle();
    targets_.reset();
    targets_ = std::make_unique<FrameTargets>(context_, *resources_, settings.scene, spec);
    ++targetSetsBuilt_;
    return true;
}

// The targets of the settings prefetch() or prepare() last found one key press away with others,
// built once their gamma program (if any) is compiled, and their gamma pass dispatched once:
// llvmpipe builds a compute shader's code at its first dispatch, which would otherwise fall in
// the first frame after the key. Spares of another extent are dropped; at most kSpares are kept,
// the oldest going first.
void LiveRenderer::buildSpare() {
    const TargetSpec spec = specOf(*spareFor_);
    const bool built = (targets_ && targets_->spec == spec) ||
                       std::ranges::any_of(spares_, [&](const auto& t) { return t->spec == spec; });
    if (built) {
        spareFor_.reset();
        return;
    }
    if (const auto gamma = gammaVariantOf(context_, spec); gamma && !resources_->ready(*gamma))
        return; // the worker compiles it first
    const auto stale = [&](const std::unique_ptr<FrameTargets>& t) {
        return t->spec.extent != spec.extent;
    };
    const bool dropping = std::ranges::any_of(spares_, stale) || spares_.size() >= kSpares;
    // Frames in flight may still use a spare: the targets before the last switch.
    if (dropping) context_.device.waitIdle();
    std::erase_if(spares_, stale);
    if (spares_.size() >= kSpares) spares_.erase(spares_.begin());
    spares_.push_back(
        std::make_unique<FrameTargets>(context_, *resources_, spareFor_->scene, spec));
    ++targetSetsBuilt_;
    if (const FrameTargets& spare = *spares_.back(); spare.gamma)
        vk::submitAndWait(context_,
                          [&](const ::vk::raii::CommandBuffer& cmd) { spare.gamma->record(cmd); });
    spareFor_.reset();
}

bool LiveRenderer::configure(const scene::Scene& scene, const LiveSettings& settings, bool wait) {
    if (scene.objects.size() != resources_->objectCount())
        throw std::logic_error("live renderer: the scene's objects changed");
    // An sRGB target where the mode does not ask for one would encode once more, silently:
    // refuse a target of the wrong kind.
    const bool srgbTarget = settings.targetFormat == ::vk::Format::eB8G8R8A8Srgb ||
                            settings.targetFormat == ::vk::Format::eR8G8B8A8Srgb;
    if (srgbTarget != scene::implies(settings.output.gamma).srgbAttachment)
        throwIo("render target " + ::vk::to_string(settings.targetFormat) +
                " does not suit --gamma " + std::string(scene::name(settings.output.gamma)));
    resources_->collect();
    // What was one key press away from the settings before may be two from these; prefetch()
    // queues their neighbours again.
    resources_->dropAhead();
    // Textures are uploaded here: an upload is device work on the one queue, which a frame
    // would wait behind wherever it was submitted (prefetch() uploads them ahead of the key).
    resources_->textures(settings.output.textureDecode);
    Settings wanted{.scene = scene, .live = settings};
    // The frames before can go on only where their targets fit the caller's images.
    const bool fits = fitsTargets(settings);
    wanted_.reset();
    if (wait || !fits) return apply(wanted);
    // The shininess alone changed: the runtime exponent draws every value with one variant.
    Settings runtime = wanted, drawnRuntime = drawn_;
    runtime.runtime = drawnRuntime.runtime = true;
    const bool exponentOnly = keysOf(runtime) == keysOf(drawnRuntime);
    if (compiledFor(wanted)) return apply(wanted);
    wanted_ = Wanted{.settings = wanted,
                     .since = std::chrono::steady_clock::now(),
                     .exponentOnly = exponentOnly};
    if (exponentOnly && readyFor(runtime)) {
        wanted_->runtimeDrawn = true;
        return apply(runtime);
    }
    if (!exponentOnly) readyFor(wanted); // queued; record() switches once compiled
    return false;
}

bool LiveRenderer::fitsTargets(const LiveSettings& settings) const {
    if (!pass_ || !targets_ || targets_->spec.extent != settings.extent ||
        drawn_.live.readLinear != settings.readLinear)
        return false;
    const auto* caller = std::get_if<CallerImage>(&targets_->spec.destination);
    if (!caller) return false;
    const ::vk::Format drawn = caller->format;
    return drawn == settings.targetFormat ||
           (settings.eitherEncoding &&
            drawn == siblingFormat(settings.targetFormat, drawn_.live.output.gamma));
}

// `scene` under `output` in this renderer's images, from the settings last configured (drawn
// yet or not): a format of the kind, sRGB or UNORM, the output asks for.
LiveRenderer::Settings LiveRenderer::oneAway(const scene::Scene& scene,
                                             const scene::ResolvedOutput& output) const {
    const Settings& from = wanted_ ? wanted_->settings : drawn_;
    Settings next{.scene = scene, .live = from.live};
    next.live.output = output;
    next.live.targetFormat = siblingFormat(from.live.targetFormat, output.gamma);
    return next;
}

void LiveRenderer::prepare(const scene::Scene& scene, const scene::ResolvedOutput& output) {
    if (!pass_) return;
    spareFor_ = oneAway(scene, output);
    if (const auto gamma = gammaVariantOf(context_, specOf(*spareFor_)))
        resources_->gammaProgram(*gamma); // compiled here, not in the worker
    buildSpare();
}

void LiveRenderer::prefetch(const scene::Scene& scene, const scene::ResolvedOutput& output) {
    if (!pass_) return;
    constexpr auto Ahead = SceneResources::Urgency::Ahead;
    resources_->textures(output.textureDecode);
    const Settings& from = wanted_ ? wanted_->settings : drawn_;
    const Settings next = oneAway(scene, output);
    Settings runtime = next, fromRuntime = from;
    runtime.runtime = fromRuntime.runtime = true;
    if (keysOf(runtime) == keysOf(fromRuntime))
        readyFor(runtime, Ahead); // one variant for every shininess, not one per value
    else
        readyFor(next, Ahead);
    // Other targets (a change of gamma mode): built ahead once their program is compiled.
    const TargetSpec spec = specOf(next);
    if (targets_ && spec.extent == targets_->spec.extent && spec != targets_->spec)
        spareFor_ = next;
}

void LiveRenderer::finish() {
    resources_->collect();
    if (wanted_) {
        apply(wanted_->settings); // compiles here, or waits for the worker's compile
        wanted_.reset();
    }
    if (drawn_.runtime) {
        Settings exact = drawn_;
        exact.runtime = false;
        apply(exact);
    }
    resources_->collect();
}

// Takes the wanted settings once their pipelines are compiled: the specialized ones, or first
// the runtime exponent's while a shininess settles.
void LiveRenderer::advance() {
    resources_->collect();
    if (spareFor_) buildSpare();
    if (!wanted_) return;
    Wanted& w = *wanted_;
    ++w.frames;
    const bool settled =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - w.since).count() >=
        kSettleSeconds;
    // A shininess still moving is not compiled for: its value may be gone by the next frame.
    if (w.exponentOnly && !settled) {
        Settings runtime = w.settings;
        runtime.runtime = true;
        if (!w.runtimeDrawn && readyFor(runtime)) {
            w.runtimeDrawn = true;
            apply(runtime);
            if (log_)
                log_("settings drawn with the runtime exponent after " + std::to_string(w.frames) +
                     " frames");
        }
        return;
    }
    if (!readyFor(w.settings)) return;
    const int frames = w.frames;
    apply(w.settings);
    wanted_.reset();
    if (log_)
        log_("new settings drawn after " + std::to_string(frames) + " frames of the ones before");
}

void LiveRenderer::record(const ::vk::raii::CommandBuffer& cmd, const scene::Scene& scene, int slot,
                          const ColorTarget& target, vk::ImageState after) {
    if (!pass_ || !targets_) throw std::logic_error("live renderer: record() before configure()");
    advance();
    const ::vk::Extent2D extent = targets_->spec.extent;
    // The materials and lights of the settings drawn (which may be the ones before the last
    // configure()), seen from the caller's camera.
    scene::Scene drawn = drawn_.scene;
    drawn.camera = scene.camera;
    pass_->update(inputs_, slot, drawn,
                  buildGpuScene(drawn, int(extent.width), int(extent.height)));
    // The caller's view is in the encoding of the last configure()'s settings: the ones still
    // drawn after a change of encoding draw into the sibling view until the new ones take over.
    ColorTarget into = target;
    if (target.siblingView && wanted_ &&
        wanted_->settings.live.targetFormat != drawn_.live.targetFormat)
        into.view = target.siblingView;
    const bool stamps = timing_ && bool(*timestamps_);
    recordFrame(cmd, *targets_, *pass_, inputs_, slot, CallerFrame{into, after},
                {.pool = stamps ? &timestamps_ : nullptr,
                 .first = std::uint32_t(slot) * kStampCount,
                 .copies = stamps ? &*stampCopies_ : nullptr});
    stamped_[std::size_t(slot)] = {.recorded = stamps, .gamma = bool(targets_->gamma)};
}

std::optional<PassTimes> LiveRenderer::gpuTimes(int slot) const {
    const Stamped& stamped = stamped_.at(std::size_t(slot));
    if (!stamped.recorded) return std::nullopt;
    // The frame copied its stamps into host memory; the caller has waited for its fence.
    const auto* stamps =
        static_cast<const std::uint64_t*>(stampCopies_->mapped) + std::size_t(slot) * kStampCount;
    const double period = context_.properties.limits.timestampPeriod * 1e-6; // ns → ms
    auto ms = [&](Stamp a, Stamp b) {
        return double((stamps[b] - stamps[a]) & stampMask_) * period;
    };
    PassTimes times{.scene = ms(kStampStart, kStampScene),
                    .total = ms(kStampStart, kStampReadback)};
    if (stamped.gamma) times.gamma = ms(kStampScene, kStampGamma);
    return times;
}

image::ImageF LiveRenderer::linear() const {
    return targets_ ? readLinear(*targets_) : image::ImageF{};
}

} // namespace halfway::render
