// The headless renderer: its frame recorded once, submitted and timed, its images read back.
#include "render/renderer.h"

#include <chrono>
#include <cstring>

#include "base/error.h"
#include "base/memory.h"
#include "render/frame_recording.h"

namespace halfway::render {
namespace {

using Clock = std::chrono::steady_clock;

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
    const ForwardShading& shading = settings.shading();
    const ForwardTargets formats{.display = displayFormat(settings.output),
                                 .linear = settings.readLinear,
                                 .depth = shading.needsDepth(gpuScene_.visible.size())};
    pass_.emplace(*resources_, scene, formats, forwardOptions(scene, settings.output, shading),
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
    const StampClock clock = stampClock(context_);
    ::vk::CommandBufferSubmitInfo cmdInfo{.commandBuffer = *commands_.front()};
    for (int frame = 0; frame <= frames; ++frame) {
        context_.device.resetFences(*fence_);
        auto start = Clock::now();
        context_.queue.submit2(
            ::vk::SubmitInfo2{.commandBufferInfoCount = 1, .pCommandBufferInfos = &cmdInfo},
            *fence_);
        vk::waitFrame(context_, fence_);
        double wall = std::chrono::duration<double, std::milli>(Clock::now() - start).count();
        auto [result, stamps] = timestamps_.getResults<std::uint64_t>(
            0, kStampCount, kStampCount * sizeof(std::uint64_t), sizeof(std::uint64_t),
            ::vk::QueryResultFlagBits::e64 | ::vk::QueryResultFlagBits::eWait);
        if (frame == 0) continue; // warm-up: lavapipe compiles shaders at first use
        // Clang 14 lambdas cannot capture a structured binding (C++20 allows it).
        const auto& values = stamps;
        auto ms = [&](Stamp a, Stamp b) { return clock.ms(values[a], values[b]); };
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

} // namespace halfway::render
