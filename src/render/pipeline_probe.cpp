// Dummy resources for every descriptor type of halfway's layouts, and one submission per probe.
#include "render/pipeline_probe.h"

#include <algorithm>
#include <cmath>
#include <cstring>

#include "base/error.h"
#include "render/compute_pass.h"
#include "render/forward_pass.h"
#include "render/forward_shading.h"
#include "render/gpu_scene.h"
#include "vk/commands.h"
#include "vk/descriptors.h"
#include "vk/resources.h"
#include "vk/shader_module.h"

namespace halfway::render {
namespace {

constexpr ::vk::Format kProbeDisplay = ::vk::Format::eR8G8B8A8Unorm;
constexpr ::vk::DeviceSize kScratchSize = 64 * 1024; // covers decode_table's 256 floats
constexpr ::vk::DeviceSize kLinearOffset = 16, kReadbackSize = 32;

} // namespace

// Members in creation order; destruction runs bottom-up.
struct PipelineProbe::Resources {
    vk::Buffer frame;    // GpuFrame: identity view-projection
    vk::Buffer objects;  // two GpuObjects over the pixel, one per winding (either may be culled)
    vk::Buffer scratch;  // what compute modules write
    vk::Buffer readback; // the pixel drawn: display RGBA8 at 0, linear RGBA32F at 16
    vk::Image texture, display, linear;
    vk::Image textureBits; // for gamma.comp's usampler2D: an integer image
    vk::Buffer table;      // for a uniform texel buffer: gamma.comp's code table
    ::vk::raii::BufferView tableView{nullptr};
    ::vk::raii::Sampler sampler{nullptr};
    ForwardLayouts forward;
    ::vk::raii::DescriptorPool pool{nullptr};
    std::vector<::vk::raii::DescriptorSet> forwardSets;
    ForwardLayouts uber; // the uber baseline's (push constants, its own stages)
    std::vector<::vk::raii::DescriptorSet> uberSets;
    ::vk::raii::ShaderModule uberVertex{nullptr};
    ::vk::raii::ShaderModule vertex{nullptr};
};

namespace {

// Writes a dummy of each binding's type into `set`.
void fillSet(const vk::Context& context, const ::vk::raii::DescriptorSet& set,
             const std::vector<::vk::DescriptorSetLayoutBinding>& bindings,
             const vk::Buffer& uniform, const vk::Buffer& storage, const vk::Image& image,
             const ::vk::raii::Sampler& sampler) {
    vk::DescriptorWriter writer;
    for (const auto& b : bindings) {
        switch (b.descriptorType) {
        case ::vk::DescriptorType::eUniformBuffer:
            writer.writeBuffer(b.binding, b.descriptorType, *uniform.buffer);
            break;
        case ::vk::DescriptorType::eStorageBuffer:
            writer.writeBuffer(b.binding, b.descriptorType, *storage.buffer);
            break;
        case ::vk::DescriptorType::eUniformBufferDynamic: // the forward pass's object block
            writer.writeBuffer(b.binding, b.descriptorType, *storage.buffer,
                               sizeof(gpu::GpuObject));
            break;
        case ::vk::DescriptorType::eCombinedImageSampler:
            writer.writeImage(b.binding, b.descriptorType, *sampler, *image.view);
            break;
        default:
            throw std::logic_error("pipeline probe has no dummy for a descriptor type");
        }
    }
    writer.update(context.device, *set);
}

::vk::raii::DescriptorPool createPool(const vk::Context& context, std::uint32_t sets) {
    const ::vk::DescriptorPoolSize sizes[] = {
        {::vk::DescriptorType::eUniformBuffer, 4 * sets},
        {::vk::DescriptorType::eStorageBuffer, 4 * sets},
        {::vk::DescriptorType::eUniformBufferDynamic, 4 * sets},
        {::vk::DescriptorType::eCombinedImageSampler, 4 * sets}};
    return context.device.createDescriptorPool(
        {.flags = ::vk::DescriptorPoolCreateFlagBits::eFreeDescriptorSet,
         .maxSets = sets,
         .poolSizeCount = 4,
         .pPoolSizes = sizes});
}

// The probed pixel as the variant left it: both strips cover it and the attachments are
// cleared to alpha 0, so a display alpha other than 1 means no fragment shader wrote it (it
// did not run, or discarded); the float32 radiance must be finite.
void checkPixel(const vk::Buffer& readback, bool writeLinear) {
    const auto* bytes = static_cast<const std::uint8_t*>(readback.mapped);
    if (bytes[3] != 255)
        throwInput("the fragment shader wrote no pixel (display alpha " + std::to_string(bytes[3]) +
                   "/255)");
    if (!writeLinear) return;
    float linear[4];
    std::memcpy(linear, bytes + kLinearOffset, sizeof(linear));
    if (std::any_of(std::begin(linear), std::end(linear),
                    [](float x) { return !std::isfinite(x); }))
        throwInput("the fragment shader wrote a non-finite radiance (" + std::to_string(linear[0]) +
                   ", " + std::to_string(linear[1]) + ", " + std::to_string(linear[2]) + ")");
}

} // namespace

PipelineProbe::PipelineProbe(const vk::Context& context, const shader::Words& vertex)
    : context_(context), resources_(std::make_unique<Resources>()) {
    Resources& r = *resources_;
    // Large enough for either frame block; the uber baseline reads zeros past GpuFrame, written
    // here: new device memory holds whatever it held (lavapipe's is malloc's).
    const std::size_t frameBytes = std::max(sizeof(gpu::GpuFrame), sizeof(gpu::GpuUberFrame));
    r.frame = vk::createBuffer(context, frameBytes, ::vk::BufferUsageFlagBits::eUniformBuffer,
                               vk::MemoryUse::Upload);
    std::memset(r.frame.mapped, 0, frameBytes);
    gpu::GpuFrame frame{};
    frame.viewProjection = gpu::mat4(1.0f);
    for (auto& color : frame.lightColors)
        color = {1, 1, 1, 1};
    std::memcpy(r.frame.mapped, &frame, sizeof(frame));
    r.objects = vk::createBuffer(context, 2 * sizeof(gpu::GpuObject),
                                 ::vk::BufferUsageFlagBits::eStorageBuffer |
                                     ::vk::BufferUsageFlagBits::eUniformBuffer,
                                 vk::MemoryUse::Upload);
    // Two strips over the whole 1×1 target, one per winding, so the fragment shader runs
    // whichever face culling keeps; lit from above, seen from above.
    gpu::GpuObject objects[2]{};
    for (int k = 0; k < 2; ++k) {
        objects[k].albedo = {0.5f, 0.5f, 0.5f, 0.1f};
        objects[k].specular = {0.5f, 0.5f, 0.5f, 8.0f};
        objects[k].camera = {0, 0, 1, 0};
        for (auto& light : objects[k].lights)
            light = {0.25f, 0.25f, 0.5f, 0};
        for (int i = 0; i < 4; ++i) {
            const float x = (i % 2 == 0) ? -1.0f : 1.0f, y = (i / 2 == k) ? -1.0f : 1.0f;
            objects[k].polygon[i] = {2 * x, 2 * y, 0.5f, 1};
            objects[k].polygonPlane[i] = {x, y, x * 0.5f + 0.5f, y * 0.5f + 0.5f};
        }
    }
    std::memcpy(r.objects.mapped, objects, sizeof(objects));
    r.scratch = vk::createBuffer(context, kScratchSize, ::vk::BufferUsageFlagBits::eStorageBuffer,
                                 vk::MemoryUse::Readback);
    using Usage = ::vk::ImageUsageFlagBits;
    r.texture = vk::createImage(context, {.format = kProbeDisplay,
                                          .extent = {1, 1},
                                          .usage = Usage::eSampled | Usage::eTransferDst});
    r.textureBits = vk::createImage(context, {.format = ::vk::Format::eR16G16B16A16Uint,
                                              .extent = {1, 1},
                                              .usage = Usage::eSampled | Usage::eTransferDst});
    r.table = vk::createBuffer(context, 256, ::vk::BufferUsageFlagBits::eUniformTexelBuffer,
                               vk::MemoryUse::Upload);
    std::memset(r.table.mapped, 0, 256);
    r.tableView = context.device.createBufferView(
        {.buffer = *r.table.buffer, .format = ::vk::Format::eR8Uint, .range = VK_WHOLE_SIZE});
    r.display = vk::createImage(context, {.format = kProbeDisplay,
                                          .extent = {1, 1},
                                          .usage = Usage::eColorAttachment | Usage::eTransferSrc});
    r.linear = vk::createImage(context, {.format = kLinearFormat,
                                         .extent = {1, 1},
                                         .usage = Usage::eColorAttachment | Usage::eTransferSrc});
    r.readback = vk::createBuffer(context, kReadbackSize, ::vk::BufferUsageFlagBits::eTransferDst,
                                  vk::MemoryUse::Readback);
    r.sampler = context.device.createSampler(
        {.magFilter = ::vk::Filter::eNearest, .minFilter = ::vk::Filter::eNearest});
    vk::submitAndWait(context, [&](const ::vk::raii::CommandBuffer& cmd) {
        vk::imageBarrier(cmd, *r.texture.image, vk::ImageState::Undefined,
                         vk::ImageState::TransferDst);
        cmd.clearColorImage(
            *r.texture.image, ::vk::ImageLayout::eTransferDstOptimal,
            ::vk::ClearColorValue{.float32 = std::array<float, 4>{0.5f, 0.5f, 0.5f, 1}},
            ::vk::ImageSubresourceRange{
                .aspectMask = ::vk::ImageAspectFlagBits::eColor, .levelCount = 1, .layerCount = 1});
        vk::imageBarrier(cmd, *r.texture.image, vk::ImageState::TransferDst,
                         vk::ImageState::FragmentSampled);
        vk::imageBarrier(cmd, *r.textureBits.image, vk::ImageState::Undefined,
                         vk::ImageState::TransferDst);
        cmd.clearColorImage(
            *r.textureBits.image, ::vk::ImageLayout::eTransferDstOptimal,
            ::vk::ClearColorValue{.uint32 = std::array<std::uint32_t, 4>{0x3800, 0x3800, 0x3800,
                                                                         0x3C00}}, // halfs 0.5, 1
            ::vk::ImageSubresourceRange{
                .aspectMask = ::vk::ImageAspectFlagBits::eColor, .levelCount = 1, .layerCount = 1});
        vk::imageBarrier(cmd, *r.textureBits.image, vk::ImageState::TransferDst,
                         vk::ImageState::ComputeSampled);
    });

    r.forward = createForwardLayouts(context, forwardShading(scene::ShaderKind::Specialized));
    r.pool = createPool(context, 5);
    const ::vk::DescriptorSetLayout layouts[] = {*r.forward.frame, *r.forward.texture,
                                                 *r.forward.object};
    r.forwardSets = context.device.allocateDescriptorSets(
        {.descriptorPool = *r.pool, .descriptorSetCount = 3, .pSetLayouts = layouts});
    fillSet(context, r.forwardSets[0],
            layoutBindings({"forward.vert", "forward.frag"}, HW_SET_FRAME), r.frame, r.objects,
            r.texture, r.sampler);
    fillSet(context, r.forwardSets[1],
            layoutBindings({"forward.vert", "forward.frag"}, HW_SET_TEXTURE), r.frame, r.objects,
            r.texture, r.sampler);
    fillSet(context, r.forwardSets[2], forwardObjectBindings(), r.frame, r.objects, r.texture,
            r.sampler);
    r.vertex = vk::createShaderModule(context, vertex);
    r.uber = createForwardLayouts(context, forwardShading(scene::ShaderKind::Uber));
    const ::vk::DescriptorSetLayout uberLayouts[] = {*r.uber.frame, *r.uber.texture};
    r.uberSets = context.device.allocateDescriptorSets(
        {.descriptorPool = *r.pool, .descriptorSetCount = 2, .pSetLayouts = uberLayouts});
    fillSet(context, r.uberSets[0], layoutBindings({"uber.vert", "uber.frag"}, HW_SET_FRAME),
            r.frame, r.objects, r.texture, r.sampler);
    fillSet(context, r.uberSets[1], layoutBindings({"uber.vert", "uber.frag"}, HW_SET_TEXTURE),
            r.frame, r.objects, r.texture, r.sampler);
    r.uberVertex = vk::createShaderModule(context, vk::loadModule("uber.vert"));
}

PipelineProbe::~PipelineProbe() = default;

void PipelineProbe::drawForward(const shader::Words& fragment, bool writeLinear,
                                scene::ShaderKind shader) {
    Resources& r = *resources_;
    const ForwardShading& shading = forwardShading(shader);
    const bool uber = shader == scene::ShaderKind::Uber; // which of the probe's dummies
    const ForwardLayouts& layouts = uber ? r.uber : r.forward;
    const auto& sets = uber ? r.uberSets : r.forwardSets;
    const auto module = vk::createShaderModule(context_, fragment);
    const auto pipeline = createForwardPipeline(
        context_, shading, layouts.pipeline, uber ? r.uberVertex : r.vertex, module,
        {.display = kProbeDisplay, .linear = writeLinear, .depth = false});
    vk::submitAndWait(context_, [&](const ::vk::raii::CommandBuffer& cmd) {
        std::vector<::vk::RenderingAttachmentInfo> colors;
        for (const vk::Image* image : {&r.display, &r.linear}) {
            if (image == &r.linear && !writeLinear) break;
            vk::imageBarrier(cmd, *image->image, vk::ImageState::Undefined,
                             vk::ImageState::ColorAttachment);
            colors.push_back({.imageView = *image->view,
                              .imageLayout = ::vk::ImageLayout::eColorAttachmentOptimal,
                              .loadOp = ::vk::AttachmentLoadOp::eClear,
                              .storeOp = ::vk::AttachmentStoreOp::eStore});
        }
        const ::vk::Extent2D extent{1, 1};
        cmd.beginRendering({.renderArea = {.offset = {0, 0}, .extent = extent},
                            .layerCount = 1,
                            .colorAttachmentCount = std::uint32_t(colors.size()),
                            .pColorAttachments = colors.data()});
        cmd.setViewport(0, ::vk::Viewport{.width = 1, .height = 1, .minDepth = 0, .maxDepth = 1});
        cmd.setScissor(0, ::vk::Rect2D{.offset = {0, 0}, .extent = extent});
        cmd.bindPipeline(::vk::PipelineBindPoint::eGraphics, *pipeline);
        if (shading.objectSet()) // both strips read object 0's block: the same lights
            cmd.bindDescriptorSets(::vk::PipelineBindPoint::eGraphics, *layouts.pipeline, 0,
                                   {*sets[0], *sets[1], *sets[2]}, {0u});
        else
            cmd.bindDescriptorSets(::vk::PipelineBindPoint::eGraphics, *layouts.pipeline, 0,
                                   {*sets[0], *sets[1]}, {});
        if (shading.pushConstantSize() >
            0) { // an object lit from above: modes 0 (Phong, no texture)
            gpu::GpuUberObject object{.normal = {0, 0, -1, -0.5f},
                                      .albedo = {0.5f, 0.5f, 0.5f, 0.1f},
                                      .specular = {0.5f, 0.5f, 0.5f, 8.0f}};
            cmd.pushConstants<gpu::GpuUberObject>(*layouts.pipeline,
                                                  ::vk::ShaderStageFlagBits::eFragment, 0, object);
        }
        cmd.draw(4, 2, 0, 0);
        cmd.endRendering();
        // Read the pixel back: a variant that fails only when it runs must show here.
        for (const vk::Image* image : {&r.display, &r.linear}) {
            if (image == &r.linear && !writeLinear) break;
            vk::imageBarrier(cmd, *image->image, vk::ImageState::ColorAttachment,
                             vk::ImageState::TransferSrc);
            cmd.copyImageToBuffer(
                *image->image, ::vk::ImageLayout::eTransferSrcOptimal, *r.readback.buffer,
                ::vk::BufferImageCopy{
                    .bufferOffset = image == &r.linear ? kLinearOffset : 0,
                    .imageSubresource = {.aspectMask = ::vk::ImageAspectFlagBits::eColor,
                                         .layerCount = 1},
                    .imageExtent = {1, 1, 1}});
        }
        vk::memoryBarrier(cmd, vk::MemoryState::TransferWrite, vk::MemoryState::HostRead);
    });
    checkPixel(r.readback, writeLinear);
}

void PipelineProbe::dispatch(const ModuleSlot& slot, const shader::Words& compute) {
    Resources& r = *resources_;
    // A dummy of each binding's type, as fillSet writes for the forward layouts. gamma.comp
    // reads its image's bits through an integer view (usampler2D).
    const bool integerImage = slot.name == "gamma.comp";
    std::vector<ComputeResource> resources;
    for (std::uint32_t set = 0; set < setCount({slot.name}); ++set)
        for (const auto& b : layoutBindings({slot.name}, set))
            resources.push_back(
                {.set = set,
                 .binding = b.binding,
                 .image = {.sampler = *r.sampler,
                           .imageView = integerImage ? *r.textureBits.view : *r.texture.view,
                           .imageLayout = ::vk::ImageLayout::eShaderReadOnlyOptimal},
                 .buffer = {.buffer = b.descriptorType == ::vk::DescriptorType::eUniformBuffer
                                          ? *r.frame.buffer
                                          : *r.scratch.buffer,
                            .range = VK_WHOLE_SIZE},
                 .texelBuffer = *r.tableView});
    const ComputePass pass(context_, slot.name, compute, resources);
    const std::vector<std::byte> zeros(pass.pushConstantSize());
    vk::submitAndWait(context_, [&](const ::vk::raii::CommandBuffer& cmd) {
        pass.dispatch(cmd, 1, 1, 1, zeros);
    });
}

} // namespace halfway::render
