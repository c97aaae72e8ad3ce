// The specialized pipelines and the uber baseline, each as its own implementation of the
// forward shading.
#include "render/forward_shading.h"

#include <cstring>

#include "render/pipeline_interface.h"
#include "shading.h"
#include "shading/shading_constants.h"

namespace halfway::render {

std::vector<::vk::DescriptorSetLayoutBinding> ForwardShading::setBindings(std::uint32_t set) const {
    const ForwardStages slots = stages();
    std::vector<::vk::DescriptorSetLayoutBinding> out =
        layoutBindings({slots.vertex, slots.fragment}, set);
    if (set == HW_SET_OBJECT) // the same buffer at each draw's offset
        for (auto& b : out)
            b.descriptorType = ::vk::DescriptorType::eUniformBufferDynamic;
    return out;
}

std::size_t ForwardShading::objectBlockSize() const {
    return sizeof(gpu::GpuObject);
}

std::vector<ForwardShading::ObjectBinding> ForwardShading::objectBindings() const {
    return {{.binding = HW_BINDING_OBJECT, .offset = 0, .size = sizeof(gpu::GpuObject)}};
}

void ForwardShading::writeObjects(void* objects, const scene::Scene&, const GpuScene& gpuScene,
                                  const ForwardOptions&, std::span<const int>) const {
    std::memcpy(objects, gpuScene.objects.data(), sizeof(gpu::GpuObject) * gpuScene.objects.size());
}

namespace {

const char* textureName(int mode) {
    switch (mode) {
    case shading::kTextureSample:
        return "sampled";
    case shading::kTextureShaderDecode:
        return "sampled+pow2.2";
    case shading::kTextureDecodeAfterFilter:
        return "sampled-unorm+srgb-fit";
    default:
        return "constant";
    }
}

// A pipeline per variant: every switch is a specialization constant, the lights past
// HW_VARYING_LIGHTS come from the object's block.
class SpecializedShading final : public ForwardShading {
  public:
    scene::ShaderKind kind() const override { return scene::ShaderKind::Specialized; }
    ForwardStages stages() const override { return {"forward.vert", "forward.frag"}; }
    bool objectSet() const override { return true; }
    std::uint32_t pushConstantSize() const override { return 0; }
    // Overlap needs a depth test only where two quads can be seen.
    bool needsDepth(std::size_t visible) const override { return visible > 1; }
    bool texturesEveryObject() const override { return false; }

    ForwardVariant variant(const scene::Scene& scene, int object, int textureMode,
                           const ForwardOptions& options, bool writeLinear) const override {
        return variantOf(scene, object, textureMode, options, writeLinear);
    }
    std::pair<shader::Words, shader::Words> modules(const ModuleSource& source,
                                                    const ForwardVariant& variant) const override {
        const shader::SpecValue vertexValues[] = {
            {HW_SPEC_LIGHT_COUNT, std::uint32_t(variant.lightCount)}};
        return {shader::specialize(source("forward.vert"), vertexValues, "forward.vert"),
                shader::specialize(source("forward.frag"), specValues(variant), "forward.frag")};
    }

    std::size_t frameBlockSize() const override { return sizeof(gpu::GpuFrame); }
    void writeFrame(void* block, const scene::Scene&, const GpuScene& gpuScene,
                    const ForwardOptions&) const override {
        std::memcpy(block, &gpuScene.frame, sizeof(gpuScene.frame));
    }
    void fillDraw(ForwardDraw& draw, const scene::Scene& scene, int) const override {
        draw.objectBlock = scene.lights.size() > HW_VARYING_LIGHTS;
    }

    std::string describe(const ForwardVariant& v) const override {
        using scene::fromConstant;
        return "pipeline forward: specular=" +
               std::string(scene::name(fromConstant<scene::SpecularModel>(v.specularModel))) +
               " lights=" + std::to_string(v.lightCount) +
               " attenuation=" + std::to_string(v.attenuation) +
               " encode=" + (v.encode == shading::kEncodeShader ? "shader" : "none") +
               " transfer=" + std::to_string(v.transfer) + " albedo=" + textureName(v.textureMode) +
               (v.view != shading::kViewFinal
                    ? " view=" + std::string(scene::name(fromConstant<scene::View>(v.view)))
                    : "") +
               (v.normalMap ? " +normal-map" : "") + (v.specularMap ? " +specular-map" : "") +
               (v.writeLinear ? " +linear" : "");
    }
    std::string describeKey(const ForwardVariant& variant,
                            const ForwardTargets& targets) const override {
        return describeVariant(variant) + " display=" + ::vk::to_string(targets.display) +
               (targets.depth ? " +depth" : "");
    }
};

// The uber baseline: one pipeline, the switches read at run time from the frame block
// (gpu_layout.h's GpuUberFrame) and each draw's push constants (GpuUberObject).
class UberShading final : public ForwardShading {
  public:
    scene::ShaderKind kind() const override { return scene::ShaderKind::Uber; }
    ForwardStages stages() const override { return {"uber.vert", "uber.frag"}; }
    bool objectSet() const override { return false; }
    std::uint32_t pushConstantSize() const override { return sizeof(gpu::GpuUberObject); }
    // Like LearnOpenGL, always a depth test.
    bool needsDepth(std::size_t) const override { return true; }
    // It samples in every draw: a runtime switch skips nothing on a CPU rasterizer.
    bool texturesEveryObject() const override { return true; }

    // The one pipeline's key says only whether it writes --exr.
    ForwardVariant variant(const scene::Scene&, int, int, const ForwardOptions&,
                           bool writeLinear) const override {
        return {.writeLinear = writeLinear ? VK_TRUE : VK_FALSE};
    }
    std::pair<shader::Words, shader::Words> modules(const ModuleSource& source,
                                                    const ForwardVariant& variant) const override {
        const shader::SpecValue values[] = {
            {HW_SPEC_WRITE_LINEAR, std::uint32_t(variant.writeLinear)}};
        return {source("uber.vert"), shader::specialize(source("uber.frag"), values, "uber.frag")};
    }

    std::size_t frameBlockSize() const override { return sizeof(gpu::GpuUberFrame); }
    // The lights camera-relative, the switches as values.
    void writeFrame(void* block, const scene::Scene& scene, const GpuScene& gpuScene,
                    const ForwardOptions& options) const override {
        gpu::GpuUberFrame frame{};
        frame.viewProjection = gpuScene.frame.viewProjection;
        for (std::size_t i = 0; i < scene.lights.size(); ++i) {
            frame.lightPositions[i] =
                glm::vec4(glm::dvec4(scene.lights[i].position - scene.camera.position, 1.0));
            frame.lightColors[i] = gpuScene.frame.lightColors[i];
        }
        frame.switches = {options.attenuation, options.encode, options.transfer,
                          std::int32_t(scene.lights.size())};
        frame.params =
            glm::vec4(float(options.minLightDistance * options.minLightDistance),
                      float(1.0 / options.minLightDistance), float(options.gammaValue), 0);
        std::memcpy(block, &frame, sizeof(frame));
    }
    void fillDraw(ForwardDraw& draw, const scene::Scene& scene, int textureMode) const override {
        const scene::Quad& quad = scene.objects[std::size_t(draw.object)];
        const scene::Material& m = quad.material;
        const glm::dvec3 center = quad.center - scene.camera.position;
        draw.push = gpu::GpuUberObject{
            .normal = glm::vec4(glm::dvec4(quad.normal, glm::dot(quad.normal, center))),
            .albedo = glm::vec4(glm::dvec4(m.albedo, m.ambient)),
            .specular = glm::vec4(glm::dvec4(m.specular.color, m.specular.shininess)),
            .modes = {shading::specularConstant(m.specular.model), textureMode,
                      m.specular.fromAlbedo ? 1 : 0, 0}};
    }

    std::string describe(const ForwardVariant& v) const override {
        return std::string("pipeline forward: uber (runtime switches)") +
               (v.writeLinear ? " +linear" : "");
    }
    std::string describeKey(const ForwardVariant& v, const ForwardTargets&) const override {
        return std::string("uber") + (v.writeLinear ? " +linear" : "");
    }
};

} // namespace

const ForwardShading& forwardShading(scene::ShaderKind kind) {
    static const SpecializedShading specialized;
    static const UberShading uber;
    switch (kind) {
    case scene::ShaderKind::Uber:
        return uber;
    case scene::ShaderKind::Specialized:
        break;
    }
    return specialized;
}

} // namespace halfway::render
