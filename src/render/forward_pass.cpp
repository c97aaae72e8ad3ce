// The forward pass: descriptor layouts, pipeline creation, each object's variant, and the draws.
#include "render/forward_pass.h"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstring>
#include <sstream>

#include "render/forward_shading.h"
#include "render/frame_inputs.h"
#include "render/pipeline_interface.h"
#include "render/scene_resources.h"
#include "shading.h"
#include "shading/shading_constants.h"

namespace halfway::render {
namespace {

// Map entries from offsetof, so the struct and the shader's constant_ids cannot disagree silently.
constexpr ::vk::SpecializationMapEntry kVariantEntries[] = {
#define HW_VARIANT_ENTRY(id, kind, name, value)                                                    \
    {id, offsetof(ForwardVariant, name), sizeof(ForwardVariant::name)},
    HW_FORWARD_CONSTANTS(HW_VARIANT_ENTRY)
#undef HW_VARIANT_ENTRY
};

} // namespace

std::string describeVariant(const ForwardVariant& variant) {
    std::ostringstream text;
#define HW_DESCRIBE_CONSTANT(id, kind, name, value)                                                \
    text << (id == 0 ? "" : " ") << #name << "=" << variant.name;
    HW_FORWARD_CONSTANTS(HW_DESCRIBE_CONSTANT)
#undef HW_DESCRIBE_CONSTANT
    return text.str();
}

// Read through the map entries, so the values are exactly what VkSpecializationInfo would pass.
std::vector<shader::SpecValue> specValues(const ForwardVariant& variant) {
    std::vector<shader::SpecValue> values;
    for (const auto& entry : kVariantEntries) {
        std::uint32_t bits = 0;
        std::memcpy(&bits, reinterpret_cast<const char*>(&variant) + entry.offset, sizeof(bits));
        values.push_back({entry.constantID, bits});
    }
    return values;
}

::vk::raii::Pipeline createForwardPipeline(const vk::Context& context,
                                           const ForwardShading& shading,
                                           const ::vk::raii::PipelineLayout& layout,
                                           const ::vk::raii::ShaderModule& vertex,
                                           const ::vk::raii::ShaderModule& fragment,
                                           const ForwardTargets& targets, bool withCache) {
    ::vk::PipelineShaderStageCreateInfo stages[] = {
        {.stage = ::vk::ShaderStageFlagBits::eVertex, .module = *vertex, .pName = "main"},
        {.stage = ::vk::ShaderStageFlagBits::eFragment, .module = *fragment, .pName = "main"}};
    const ::vk::VertexInputBindingDescription vertexBinding{.binding = 0,
                                                            .stride = shading.vertexStride()};
    const auto attributes = shading.vertexAttributes();
    ::vk::PipelineVertexInputStateCreateInfo vertexInput{};
    if (vertexBinding.stride > 0)
        vertexInput = {.vertexBindingDescriptionCount = 1,
                       .pVertexBindingDescriptions = &vertexBinding,
                       .vertexAttributeDescriptionCount = std::uint32_t(attributes.size()),
                       .pVertexAttributeDescriptions = attributes.data()};
    ::vk::PipelineInputAssemblyStateCreateInfo assembly{
        .topology = ::vk::PrimitiveTopology::eTriangleStrip};
    ::vk::PipelineViewportStateCreateInfo viewport{.viewportCount = 1, .scissorCount = 1};
    ::vk::PipelineRasterizationStateCreateInfo raster{.polygonMode = ::vk::PolygonMode::eFill,
                                                      .cullMode = ::vk::CullModeFlagBits::eBack,
                                                      .frontFace =
                                                          ::vk::FrontFace::eCounterClockwise,
                                                      .lineWidth = 1.0f};
    ::vk::PipelineMultisampleStateCreateInfo multisample{.rasterizationSamples =
                                                             ::vk::SampleCountFlagBits::e1};
    ::vk::PipelineDepthStencilStateCreateInfo depth{.depthTestEnable = targets.depth,
                                                    .depthWriteEnable = targets.depth,
                                                    .depthCompareOp = ::vk::CompareOp::eGreater};
    using Component = ::vk::ColorComponentFlagBits;
    ::vk::PipelineColorBlendAttachmentState noBlend{
        .colorWriteMask = Component::eR | Component::eG | Component::eB | Component::eA};
    ::vk::PipelineColorBlendAttachmentState blends[] = {noBlend, noBlend};
    std::uint32_t colorCount = targets.linear ? 2 : 1;
    ::vk::PipelineColorBlendStateCreateInfo blend{.attachmentCount = colorCount,
                                                  .pAttachments = blends};
    ::vk::DynamicState dynamicStates[] = {::vk::DynamicState::eViewport,
                                          ::vk::DynamicState::eScissor};
    ::vk::PipelineDynamicStateCreateInfo dynamic{.dynamicStateCount = 2,
                                                 .pDynamicStates = dynamicStates};
    ::vk::Format colorFormats[] = {targets.display, kLinearFormat};
    ::vk::PipelineRenderingCreateInfo rendering{
        .colorAttachmentCount = colorCount,
        .pColorAttachmentFormats = colorFormats,
        .depthAttachmentFormat = targets.depth ? kDepthFormat : ::vk::Format::eUndefined};
    ::vk::GraphicsPipelineCreateInfo info{.pNext = &rendering,
                                          .stageCount = 2,
                                          .pStages = stages,
                                          .pVertexInputState = &vertexInput,
                                          .pInputAssemblyState = &assembly,
                                          .pViewportState = &viewport,
                                          .pRasterizationState = &raster,
                                          .pMultisampleState = &multisample,
                                          .pDepthStencilState = &depth,
                                          .pColorBlendState = &blend,
                                          .pDynamicState = &dynamic,
                                          .layout = *layout};
    if (!withCache) return context.device.createGraphicsPipeline(nullptr, info);
    return context.device.createGraphicsPipeline(context.pipelineCache, info);
}

std::vector<::vk::DescriptorSetLayoutBinding> forwardObjectBindings() {
    return forwardShading(scene::ShaderKind::Specialized).setBindings(HW_SET_OBJECT);
}

ForwardLayouts createForwardLayouts(const vk::Context& context, const ForwardShading& shading) {
    ForwardLayouts out;
    auto layout = [&](std::uint32_t set) {
        const auto bindings = shading.setBindings(set);
        return context.device.createDescriptorSetLayout(
            {.bindingCount = std::uint32_t(bindings.size()), .pBindings = bindings.data()});
    };
    out.frame = layout(HW_SET_FRAME);
    out.texture = layout(HW_SET_TEXTURE);
    std::vector<::vk::DescriptorSetLayout> setLayouts = {*out.frame, *out.texture};
    if (shading.objectSet()) {
        out.object = layout(HW_SET_OBJECT);
        setLayouts.push_back(*out.object);
    }
    const ::vk::PushConstantRange push{.stageFlags = ::vk::ShaderStageFlagBits::eFragment,
                                       .offset = 0,
                                       .size = shading.pushConstantSize()};
    out.pipeline =
        context.device.createPipelineLayout({.setLayoutCount = std::uint32_t(setLayouts.size()),
                                             .pSetLayouts = setLayouts.data(),
                                             .pushConstantRangeCount = push.size > 0 ? 1u : 0u,
                                             .pPushConstantRanges = &push});
    return out;
}

namespace {

// A shininess that is a whole number in [1, kMaxIntegerExponent] is baked into the pipeline
// and raised by squaring, cheaper than pow (docs/performance.md); others use pow.
std::int32_t integerExponent(double shininess) {
    if (shininess >= 1 && shininess <= shading::kMaxIntegerExponent &&
        shininess == std::floor(shininess))
        return std::int32_t(shininess);
    return 0;
}

// Whether every light's colour, as the float32 the GPU reads, has r = g = b. The lecture's
// scenes' lights are all white or grey; for them the fragment shader receives one number per
// light.
bool greyLights(const scene::Scene& scene) {
    for (const scene::Light& light : scene.lights) {
        const glm::vec3 c(light.color);
        if (c.r != c.g || c.g != c.b) return false;
    }
    return true;
}

} // namespace

ForwardVariant variantOf(const scene::Scene& scene, int object, int textureMode,
                         const ForwardOptions& options, bool writeLinear) {
    const auto& material = scene.objects[object].material;
    return {.specularModel = shading::specularConstant(material.specular.model),
            .lightCount = std::int32_t(scene.lights.size()),
            .attenuation = options.attenuation,
            .encode = options.encode,
            .transfer = options.transfer,
            .textureMode = textureMode,
            .writeLinear = writeLinear ? VK_TRUE : VK_FALSE,
            .exponent = integerExponent(material.specular.shininess),
            .specularAlbedo = material.specular.fromAlbedo ? VK_TRUE : VK_FALSE,
            .minDistance2 = float(options.minLightDistance * options.minLightDistance),
            .invMinDistance = float(1.0 / options.minLightDistance),
            .gammaValue = float(options.gammaValue),
            .greyLights = greyLights(scene) ? VK_TRUE : VK_FALSE,
            .view = options.view,
            .normalMap = options.maps.on && material.normalMap ? VK_TRUE : VK_FALSE,
            .specularMap = options.maps.on && material.specularMap ? VK_TRUE : VK_FALSE};
}

namespace {

const ForwardShading& shadingOf(const ForwardOptions& options) {
    return options.shading ? *options.shading : forwardShading(scene::ShaderKind::Specialized);
}

PipelineKey keyOf(const ForwardShading& shading, const scene::Scene& scene, int object,
                  int textureMode, const ForwardTargets& targets, const ForwardOptions& options) {
    PipelineKey key{.shading = &shading,
                    .variant = shading.variant(scene, object, textureMode, options, targets.linear),
                    .targets = targets};
    if (options.runtimeExponent) key.variant.exponent = 0;
    return key;
}

} // namespace

std::vector<PipelineKey> ForwardPass::pipelineKeys(SceneResources& resources,
                                                   const scene::Scene& scene,
                                                   const ForwardTargets& targets,
                                                   const ForwardOptions& options,
                                                   scene::TextureDecode decode) {
    const ForwardShading& shading = shadingOf(options);
    std::vector<PipelineKey> keys;
    for (int k : resources.drawable())
        keys.push_back(
            keyOf(shading, scene, k, resources.textureMode(decode, k), targets, options));
    return keys;
}

ForwardPass::ForwardPass(SceneResources& resources, const scene::Scene& scene,
                         const ForwardTargets& targets, const ForwardOptions& options,
                         scene::TextureDecode decode)
    : shading_(&shadingOf(options)), layouts_(&resources.layouts(*shading_)), options_(options) {
    objects_.resize(scene.objects.size());
    textureModes_.assign(scene.objects.size(), shading::kTextureNone);
    objectBindings_ = shading_->objectBindings().size();
    for (int k : resources.drawable()) {
        const int textureMode = resources.textureMode(decode, k);
        const PipelineKey key = keyOf(*shading_, scene, k, textureMode, targets, options);
        const ::vk::raii::Pipeline& pipeline = resources.pipeline(key);
        variants_.emplace(key.variant, &pipeline);
        textureModes_[std::size_t(k)] = textureMode;
        objects_[std::size_t(k)] = {
            .pipeline = &pipeline,
            .textureSet = resources.textureSet(decode, options.maps, *shading_, k),
        };
    }
}

void ForwardPass::update(FrameInputs& inputs, int slot, const scene::Scene& scene,
                         const GpuScene& gpuScene) const {
    FrameInputs::Slot& in = inputs.slot(slot);
    shading_->writeFrame(in.frame.mapped, scene, gpuScene, options_);
    shading_->writeObjects(in.objects.mapped, scene, gpuScene, options_, textureModes_);
    if (in.vertices) shading_->writeVertices(in.vertices->mapped, scene, gpuScene);
    in.draws.clear();
    for (int k : gpuScene.visible) {
        const ObjectDraw& o = objects_[std::size_t(k)];
        if (!o.pipeline) throw std::logic_error("forward pass: an object without a pipeline");
        ForwardDraw& draw =
            in.draws.emplace_back(ForwardDraw{.object = k,
                                              .pipeline = o.pipeline,
                                              .textureSet = o.textureSet,
                                              .vertexCount = gpuScene.vertexCount[std::size_t(k)]});
        shading_->fillDraw(draw, scene, textureModes_[std::size_t(k)]);
    }
}

void ForwardPass::record(const ::vk::raii::CommandBuffer& cmd, const FrameInputs& inputs, int slot,
                         ::vk::Extent2D extent, const ::vk::Rect2D* scissor) const {
    const FrameInputs::Slot& in = inputs.slot(slot);
    cmd.setViewport(0, ::vk::Viewport{.x = 0,
                                      .y = 0,
                                      .width = float(extent.width),
                                      .height = float(extent.height),
                                      .minDepth = 0,
                                      .maxDepth = 1});
    cmd.setScissor(0, scissor ? *scissor : ::vk::Rect2D{.offset = {0, 0}, .extent = extent});
    cmd.bindDescriptorSets(::vk::PipelineBindPoint::eGraphics, *layouts_->pipeline, HW_SET_FRAME,
                           *in.set, {});
    if (in.vertices) cmd.bindVertexBuffers(0, *in.vertices->buffer, ::vk::DeviceSize(0));
    // Every block of the object set sits in the draw's share of the object buffer.
    std::vector<std::uint32_t> offsets(objectBindings_);
    const std::uint32_t vertexStep = in.vertices ? HW_MAX_POLYGON : 0;
    const ::vk::raii::Pipeline* bound = nullptr;
    for (const ForwardDraw& draw : in.draws) {
        if (draw.pipeline != bound) {
            cmd.bindPipeline(::vk::PipelineBindPoint::eGraphics, **draw.pipeline);
            bound = draw.pipeline;
        }
        if (draw.textureSet)
            cmd.bindDescriptorSets(::vk::PipelineBindPoint::eGraphics, *layouts_->pipeline,
                                   HW_SET_TEXTURE, **draw.textureSet, {});
        if (draw.objectBlock) {
            std::fill(offsets.begin(), offsets.end(),
                      std::uint32_t(std::size_t(draw.object) * shading_->objectBlockSize()));
            cmd.bindDescriptorSets(::vk::PipelineBindPoint::eGraphics, *layouts_->pipeline,
                                   HW_SET_OBJECT, *in.objectSet, offsets);
        }
        if (draw.push)
            cmd.pushConstants<gpu::GpuUberObject>(
                *layouts_->pipeline, ::vk::ShaderStageFlagBits::eFragment, 0, *draw.push);
        // firstInstance indexes the objects; a vertex buffer holds HW_MAX_POLYGON an object.
        cmd.draw(std::uint32_t(draw.vertexCount), 1, vertexStep * std::uint32_t(draw.object),
                 std::uint32_t(draw.object));
    }
}

std::vector<std::string> ForwardPass::describe() const {
    std::vector<std::string> lines;
    for (const auto& [variant, pipeline] : variants_)
        lines.push_back(shading_->describe(variant));
    return lines;
}

} // namespace halfway::render
