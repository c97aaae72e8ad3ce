// Forward pass set-up: descriptor layouts, the variants' pipelines (one per specialization),
// descriptor sets, and the draws.
#include "render/forward_pass.h"

#include <cmath>
#include <cstddef>
#include <cstring>

#include "render/pipeline_interface.h"
#include "shading.h"
#include "vk/commands.h"
#include "vk/shader_module.h"

namespace halfway::render {
namespace {

// A 1×1 white RGBA8 texture, ready to sample.
vk::Image blankTexture(const vk::Context& context) {
    vk::Image image = vk::createImage(context, {.format = ::vk::Format::eR8G8B8A8Unorm,
                                                .extent = {1, 1},
                                                .usage = ::vk::ImageUsageFlagBits::eSampled |
                                                         ::vk::ImageUsageFlagBits::eTransferDst});
    vk::submitAndWait(context, [&](const ::vk::raii::CommandBuffer& cmd) {
        vk::imageBarrier(cmd, *image.image, vk::ImageState::Undefined, vk::ImageState::TransferDst);
        cmd.clearColorImage(
            *image.image, ::vk::ImageLayout::eTransferDstOptimal,
            ::vk::ClearColorValue{.float32 = std::array<float, 4>{1, 1, 1, 1}},
            ::vk::ImageSubresourceRange{
                .aspectMask = ::vk::ImageAspectFlagBits::eColor, .levelCount = 1, .layerCount = 1});
        vk::imageBarrier(cmd, *image.image, vk::ImageState::TransferDst,
                         vk::ImageState::FragmentSampled);
    });
    return image;
}

// Map entries from offsetof, so the struct and the shader's constant_ids cannot disagree silently.
constexpr ::vk::SpecializationMapEntry kVariantEntries[] = {
    {HW_SPEC_SPECULAR_MODEL, offsetof(ForwardVariant, specularModel), sizeof(std::int32_t)},
    {HW_SPEC_LIGHT_COUNT, offsetof(ForwardVariant, lightCount), sizeof(std::int32_t)},
    {HW_SPEC_ATTENUATION, offsetof(ForwardVariant, attenuation), sizeof(std::int32_t)},
    {HW_SPEC_ENCODE, offsetof(ForwardVariant, encode), sizeof(std::int32_t)},
    {HW_SPEC_TRANSFER, offsetof(ForwardVariant, transfer), sizeof(std::int32_t)},
    {HW_SPEC_TEXTURE, offsetof(ForwardVariant, texture), sizeof(std::int32_t)},
    {HW_SPEC_WRITE_LINEAR, offsetof(ForwardVariant, writeLinear), sizeof(VkBool32)},
    {HW_SPEC_EXPONENT, offsetof(ForwardVariant, exponent), sizeof(std::int32_t)},
    {HW_SPEC_SPECULAR_ALBEDO, offsetof(ForwardVariant, specularAlbedo), sizeof(VkBool32)},
    {HW_SPEC_MIN_DISTANCE2, offsetof(ForwardVariant, minDistance2), sizeof(float)},
    {HW_SPEC_INV_MIN_DISTANCE, offsetof(ForwardVariant, invMinDistance), sizeof(float)},
    {HW_SPEC_GAMMA_VALUE, offsetof(ForwardVariant, gammaValue), sizeof(float)},
};

const char* modelName(int model) {
    return model == shading::kSpecularPhong ? "phong" : "blinn-phong";
}
const char* textureName(int mode) {
    switch (mode) {
    case shading::kTextureSample:
        return "sampled";
    case shading::kTextureShaderDecode:
        return "sampled+pow2.2";
    default:
        return "constant";
    }
}

// The uber baseline's frame block: the lights camera-relative, the switches as values.
gpu::GpuUberFrame uberFrame(const scene::Scene& scene, const GpuScene& gpuScene,
                            const ForwardOptions& options) {
    gpu::GpuUberFrame frame{};
    frame.viewProjection = gpuScene.frame.viewProjection;
    for (std::size_t i = 0; i < scene.lights.size(); ++i) {
        frame.lightPositions[i] =
            glm::vec4(glm::dvec4(scene.lights[i].position - scene.camera.position, 1.0));
        frame.lightColors[i] = gpuScene.frame.lightColors[i];
    }
    frame.switches = {options.attenuation, options.encode, options.transfer,
                      std::int32_t(scene.lights.size())};
    frame.params = glm::vec4(float(options.minLightDistance * options.minLightDistance),
                             float(1.0 / options.minLightDistance), float(options.gammaValue), 0);
    return frame;
}

gpu::GpuUberObject uberObject(const scene::Scene& scene, int k, int textureMode) {
    const scene::Quad& quad = scene.objects[std::size_t(k)];
    const scene::Material& m = quad.material;
    const glm::dvec3 center = quad.center - scene.camera.position;
    return {.normal = glm::vec4(glm::dvec4(quad.normal, glm::dot(quad.normal, center))),
            .albedo = glm::vec4(glm::dvec4(m.albedo, m.ambient)),
            .specular = glm::vec4(glm::dvec4(m.specular.color, m.specular.shininess)),
            .modes = {m.specular.model == scene::SpecularModel::Phong
                          ? shading::kSpecularPhong
                          : shading::kSpecularBlinnPhong,
                      textureMode, m.specular.fromAlbedo ? 1 : 0, 0}};
}

} // namespace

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
                                           const ::vk::raii::PipelineLayout& layout,
                                           const ::vk::raii::ShaderModule& vertex,
                                           const ::vk::raii::ShaderModule& fragment,
                                           const ForwardTargets& targets) {
    ::vk::PipelineShaderStageCreateInfo stages[] = {
        {.stage = ::vk::ShaderStageFlagBits::eVertex, .module = *vertex, .pName = "main"},
        {.stage = ::vk::ShaderStageFlagBits::eFragment, .module = *fragment, .pName = "main"}};
    ::vk::PipelineVertexInputStateCreateInfo vertexInput{};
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
    return context.device.createGraphicsPipeline(context.pipelineCache, info);
}

ForwardLayouts createForwardLayouts(const vk::Context& context, bool uber) {
    ForwardLayouts out;
    auto bindings = [uber](std::uint32_t set) {
        return uber ? layoutBindings({"uber.vert", "uber.frag"}, set)
                    : layoutBindings({"forward.vert", "forward.frag"}, set);
    };
    const auto frameBindings = bindings(HW_SET_FRAME);
    out.frame = context.device.createDescriptorSetLayout(
        {.bindingCount = std::uint32_t(frameBindings.size()), .pBindings = frameBindings.data()});
    const auto textureBindings = bindings(HW_SET_TEXTURE);
    out.texture = context.device.createDescriptorSetLayout(
        {.bindingCount = std::uint32_t(textureBindings.size()),
         .pBindings = textureBindings.data()});
    const ::vk::DescriptorSetLayout setLayouts[] = {*out.frame, *out.texture};
    const ::vk::PushConstantRange push{.stageFlags = ::vk::ShaderStageFlagBits::eFragment,
                                       .offset = 0,
                                       .size = sizeof(gpu::GpuUberObject)};
    out.pipeline = context.device.createPipelineLayout({.setLayoutCount = 2,
                                                        .pSetLayouts = setLayouts,
                                                        .pushConstantRangeCount = uber ? 1u : 0u,
                                                        .pPushConstantRanges = &push});
    return out;
}

// A shininess that is a whole number in [1, kMaxIntegerExponent] is baked into the pipeline
// and raised by squaring (11–15% of a lavapipe frame in the prototype); others use pow.
std::int32_t integerExponent(double shininess) {
    if (shininess >= 1 && shininess <= shading::kMaxIntegerExponent &&
        shininess == std::floor(shininess))
        return std::int32_t(shininess);
    return 0;
}

ForwardVariant variantOf(const scene::Scene& scene, int object, int textureMode,
                         const ForwardOptions& options, bool writeLinear) {
    const auto& material = scene.objects[object].material;
    return {.specularModel = material.specular.model == scene::SpecularModel::Phong
                                 ? shading::kSpecularPhong
                                 : shading::kSpecularBlinnPhong,
            .lightCount = std::int32_t(scene.lights.size()),
            .attenuation = options.attenuation,
            .encode = options.encode,
            .transfer = options.transfer,
            .texture = textureMode,
            .writeLinear = writeLinear ? VK_TRUE : VK_FALSE,
            .exponent = integerExponent(material.specular.shininess),
            .specularAlbedo = material.specular.fromAlbedo ? VK_TRUE : VK_FALSE,
            .minDistance2 = float(options.minLightDistance * options.minLightDistance),
            .invMinDistance = float(1.0 / options.minLightDistance),
            .gammaValue = float(options.gammaValue)};
}

ForwardPass::ForwardPass(const vk::Context& context, const scene::Scene& scene,
                         const GpuScene& gpuScene, const TextureSet& textures,
                         const ForwardTargets& targets, const ForwardOptions& options)
    : uber_(options.uber), options_(options) {
    layouts_ = createForwardLayouts(context, uber_);
    // The objects that may be drawn: the visible ones, or with a moving camera every one, so
    // that turning the camera never compiles a pipeline.
    std::vector<int> drawable = gpuScene.visible;
    if (options.everyObject) {
        drawable.resize(scene.objects.size());
        for (std::size_t k = 0; k < drawable.size(); ++k)
            drawable[k] = int(k);
    }

    // One texture set per textured object (at most 256: small, and simple to index); the uber
    // baseline gives every object one.
    std::vector<int> textured;
    for (int k : drawable)
        if (uber_ || textures.textureOf(k) >= 0) textured.push_back(k);
    const auto slots = std::uint32_t(std::max(options.framesInFlight, 1));
    const ::vk::DescriptorPoolSize poolSizes[] = {
        {::vk::DescriptorType::eUniformBuffer, slots},
        {::vk::DescriptorType::eStorageBuffer, slots},
        {::vk::DescriptorType::eCombinedImageSampler,
         std::uint32_t(std::max<std::size_t>(textured.size(), 1))}};
    descriptorPool_ = context.device.createDescriptorPool(
        {.flags = ::vk::DescriptorPoolCreateFlagBits::eFreeDescriptorSet,
         .maxSets = std::uint32_t(slots + textured.size()),
         .poolSizeCount = textured.empty() ? 2u : 3u,
         .pPoolSizes = poolSizes});

    // The frame inputs, one copy per frame in flight, rewritten by update().
    std::vector<::vk::WriteDescriptorSet> writes;
    std::vector<::vk::DescriptorBufferInfo> bufferInfos(2 * slots);
    for (std::uint32_t i = 0; i < slots; ++i) {
        FrameInputs& in = frames_.emplace_back(FrameInputs{
            .frame =
                vk::createBuffer(context, uber_ ? sizeof(gpu::GpuUberFrame) : sizeof(gpu::GpuFrame),
                                 ::vk::BufferUsageFlagBits::eUniformBuffer, vk::MemoryUse::Upload),
            .objects = vk::createBuffer(
                context, sizeof(gpu::GpuObject) * std::max<std::size_t>(scene.objects.size(), 1),
                ::vk::BufferUsageFlagBits::eStorageBuffer, vk::MemoryUse::Upload)});
        in.set = std::move(context.device
                               .allocateDescriptorSets({.descriptorPool = *descriptorPool_,
                                                        .descriptorSetCount = 1,
                                                        .pSetLayouts = &*layouts_.frame})
                               .front());
        bufferInfos[2 * i] = ::vk::DescriptorBufferInfo{
            .buffer = *in.frame.buffer, .offset = 0, .range = VK_WHOLE_SIZE};
        bufferInfos[2 * i + 1] = ::vk::DescriptorBufferInfo{
            .buffer = *in.objects.buffer, .offset = 0, .range = VK_WHOLE_SIZE};
        writes.push_back({.dstSet = *in.set,
                          .dstBinding = HW_BINDING_FRAME,
                          .descriptorCount = 1,
                          .descriptorType = ::vk::DescriptorType::eUniformBuffer,
                          .pBufferInfo = &bufferInfos[2 * i]});
        writes.push_back({.dstSet = *in.set,
                          .dstBinding = HW_BINDING_OBJECTS,
                          .descriptorCount = 1,
                          .descriptorType = ::vk::DescriptorType::eStorageBuffer,
                          .pBufferInfo = &bufferInfos[2 * i + 1]});
    }
    std::vector<::vk::DescriptorImageInfo> imageInfos(textured.size());
    if (!textured.empty()) {
        std::vector<::vk::DescriptorSetLayout> layouts(textured.size(), *layouts_.texture);
        textureSets_ = context.device.allocateDescriptorSets(
            {.descriptorPool = *descriptorPool_,
             .descriptorSetCount = std::uint32_t(layouts.size()),
             .pSetLayouts = layouts.data()});
        for (std::size_t i = 0; i < textured.size(); ++i) {
            int k = textured[i];
            if (textures.textureOf(k) >= 0) {
                imageInfos[i] = ::vk::DescriptorImageInfo{
                    .sampler = *textures.samplerOf(k),
                    .imageView = *textures.textures()[textures.textureOf(k)].image.view,
                    .imageLayout = ::vk::ImageLayout::eShaderReadOnlyOptimal};
            } else {
                if (!blank_) {
                    blank_ = blankTexture(context);
                    blankSampler_ = context.device.createSampler({});
                }
                imageInfos[i] = ::vk::DescriptorImageInfo{
                    .sampler = *blankSampler_,
                    .imageView = *blank_->view,
                    .imageLayout = ::vk::ImageLayout::eShaderReadOnlyOptimal};
            }
            writes.push_back({.dstSet = *textureSets_[i],
                              .dstBinding = HW_BINDING_TEXTURE,
                              .descriptorCount = 1,
                              .descriptorType = ::vk::DescriptorType::eCombinedImageSampler,
                              .pImageInfo = &imageInfos[i]});
        }
    }
    context.device.updateDescriptorSets(writes, {});

    // Modules are needed only while pipelines are created.
    const bool linear = targets.linear;
    const shader::Words vertexModule = vk::loadModule(uber_ ? "uber.vert" : "forward.vert");
    const shader::Words fragmentModule = vk::loadModule(uber_ ? "uber.frag" : "forward.frag");
    objects_.resize(scene.objects.size());
    for (int k : drawable) {
        // The uber baseline has one pipeline: its key says only whether it writes --exr.
        const int textureMode = textures.shaderMode(k);
        ForwardVariant variant = uber_ ? ForwardVariant{.writeLinear = linear ? VK_TRUE : VK_FALSE}
                                       : variantOf(scene, k, textureMode, options, linear);
        auto found = pipelines_.find(variant);
        if (found == pipelines_.end()) {
            // Specialized in SPIR-V rather than through VkSpecializationInfo, so that dead code
            // (the sampler of an untextured variant) is gone before the driver or the
            // validation layer sees the module.
            const shader::SpecValue uberValues[] = {
                {HW_SPEC_WRITE_LINEAR, std::uint32_t(variant.writeLinear)}};
            const shader::SpecValue vertexValues[] = {
                {HW_SPEC_LIGHT_COUNT, std::uint32_t(variant.lightCount)}};
            const auto fragmentShader = vk::createShaderModule(
                context,
                uber_ ? shader::specialize(fragmentModule, uberValues, "uber.frag")
                      : shader::specialize(fragmentModule, specValues(variant), "forward.frag"));
            const auto vertexShader = vk::createShaderModule(
                context, uber_ ? vertexModule
                               : shader::specialize(vertexModule, vertexValues, "forward.vert"));
            found =
                pipelines_
                    .emplace(variant, createForwardPipeline(context, layouts_.pipeline,
                                                            vertexShader, fragmentShader, targets))
                    .first;
        }
        const auto set = std::find(textured.begin(), textured.end(), k);
        objects_[std::size_t(k)] = {.pipeline = &found->second,
                                    .textureSet =
                                        set == textured.end() ? -1 : int(set - textured.begin()),
                                    .textureMode = textureMode};
    }
    for (std::uint32_t i = 0; i < slots; ++i)
        update(int(i), scene, gpuScene);
}

void ForwardPass::update(int slot, const scene::Scene& scene, const GpuScene& gpuScene) {
    FrameInputs& in = frames_[std::size_t(slot)];
    if (uber_) {
        const gpu::GpuUberFrame frame = uberFrame(scene, gpuScene, options_);
        std::memcpy(in.frame.mapped, &frame, sizeof(frame));
    } else {
        std::memcpy(in.frame.mapped, &gpuScene.frame, sizeof(gpuScene.frame));
    }
    std::memcpy(in.objects.mapped, gpuScene.objects.data(),
                sizeof(gpu::GpuObject) * gpuScene.objects.size());
    in.draws.clear();
    for (int k : gpuScene.visible) {
        const ObjectDraw& o = objects_[std::size_t(k)];
        if (!o.pipeline) throw std::logic_error("forward pass: an object without a pipeline");
        in.draws.push_back({k, o.pipeline, o.textureSet, gpuScene.vertexCount[std::size_t(k)],
                            uber_ ? uberObject(scene, k, o.textureMode) : gpu::GpuUberObject{}});
    }
}

void ForwardPass::record(const ::vk::raii::CommandBuffer& cmd, ::vk::Extent2D extent, int slot,
                         const ::vk::Rect2D* scissor) const {
    const FrameInputs& in = frames_[std::size_t(slot)];
    cmd.setViewport(0, ::vk::Viewport{.x = 0,
                                      .y = 0,
                                      .width = float(extent.width),
                                      .height = float(extent.height),
                                      .minDepth = 0,
                                      .maxDepth = 1});
    cmd.setScissor(0, scissor ? *scissor : ::vk::Rect2D{.offset = {0, 0}, .extent = extent});
    cmd.bindDescriptorSets(::vk::PipelineBindPoint::eGraphics, *layouts_.pipeline, HW_SET_FRAME,
                           *in.set, {});
    const ::vk::raii::Pipeline* bound = nullptr;
    for (const Draw& draw : in.draws) {
        if (draw.pipeline != bound) {
            cmd.bindPipeline(::vk::PipelineBindPoint::eGraphics, **draw.pipeline);
            bound = draw.pipeline;
        }
        if (draw.textureSet >= 0)
            cmd.bindDescriptorSets(::vk::PipelineBindPoint::eGraphics, *layouts_.pipeline,
                                   HW_SET_TEXTURE, *textureSets_[draw.textureSet], {});
        if (uber_)
            cmd.pushConstants<gpu::GpuUberObject>(
                *layouts_.pipeline, ::vk::ShaderStageFlagBits::eFragment, 0, draw.uber);
        cmd.draw(std::uint32_t(draw.vertexCount), 1, 0,
                 std::uint32_t(draw.object)); // firstInstance indexes the objects
    }
}

std::vector<std::string> ForwardPass::describe() const {
    std::vector<std::string> lines;
    for (const auto& [v, pipeline] : pipelines_) {
        if (uber_) {
            lines.push_back(std::string("pipeline forward: uber (runtime switches)") +
                            (v.writeLinear ? " +linear" : ""));
            continue;
        }
        lines.push_back(std::string("pipeline forward: specular=") + modelName(v.specularModel) +
                        " lights=" + std::to_string(v.lightCount) +
                        " attenuation=" + std::to_string(v.attenuation) +
                        " encode=" + (v.encode == shading::kEncodeShader ? "shader" : "none") +
                        " transfer=" + std::to_string(v.transfer) +
                        " albedo=" + textureName(v.texture) + (v.writeLinear ? " +linear" : ""));
    }
    return lines;
}

} // namespace halfway::render
