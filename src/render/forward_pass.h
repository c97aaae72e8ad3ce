// The forward pass: one draw per visible quad, through the pipeline variants the settings need.
#pragma once

#include <compare>
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "render/gpu_scene.h"
#include "render/textures.h"
#include "scene/settings.h"
#include "shader/spirv.h"
#include "shading.h"
#include "vk/resources.h"

namespace halfway::render {

// How a constant of HW_FORWARD_CONSTANTS is stored for VkSpecializationInfo: bools as VkBool32.
template <typename T> struct SpecStorage { using type = T; };
template <> struct SpecStorage<bool> { using type = VkBool32; };
template <> struct SpecStorage<int> { using type = std::int32_t; };

// The fragment shader's specialization data: one member per entry of shading.h's
// HW_FORWARD_CONSTANTS, in that order, with the shader's defaults.
struct ForwardVariant {
#define HW_VARIANT_MEMBER(id, kind, name, value)                                                   \
    SpecStorage<kind>::type name = SpecStorage<kind>::type(value);
    HW_FORWARD_CONSTANTS(HW_VARIANT_MEMBER)
#undef HW_VARIANT_MEMBER
    auto operator<=>(const ForwardVariant&) const = default;
};

// Every constant of a variant as NAME=VALUE, in HW_FORWARD_CONSTANTS' order: two variants are
// never described alike.
std::string describeVariant(const ForwardVariant& variant);

// The formats of the pass's attachments.
struct ForwardTargets {
    ::vk::Format display = ::vk::Format::eUndefined;
    bool linear = false; // a float32 radiance attachment at location 1
    bool depth = false;  // D32_SFLOAT, reversed (greater is nearer)
    auto operator<=>(const ForwardTargets&) const = default;
};

inline constexpr ::vk::Format kLinearFormat = ::vk::Format::eR32G32B32A32Sfloat;
inline constexpr ::vk::Format kDepthFormat = ::vk::Format::eD32Sfloat;

class ForwardShading;

// Per-scene choices that are the same for every object.
struct ForwardOptions {
    std::int32_t attenuation = 0;
    std::int32_t encode = 0;
    std::int32_t transfer = 0;
    std::int32_t view = 0; // kView*
    double minLightDistance = 0.01;
    double gammaValue = 2.2;
    // The forward shading the pass draws with (render/forward_shading.h): one of --shader's, or
    // a learner's; null: the specialized pipelines.
    const ForwardShading* shading = nullptr;
    // Every object's exponent read at run time (HW_SPEC_EXPONENT 0: pow of the material's
    // shininess), not baked in: one pipeline serves a shininess that keeps changing.
    bool runtimeExponent = false;
    // Whether the materials' maps are drawn, and how they are decoded.
    MapReading maps;
};

// The forward pipeline's descriptor set layouts (HW_SET_FRAME, HW_SET_TEXTURE and, where the
// shading has it, HW_SET_OBJECT) and pipeline layout, built from the module slots of
// render/pipeline_interface.h.
struct ForwardLayouts {
    ::vk::raii::DescriptorSetLayout frame{nullptr};
    ::vk::raii::DescriptorSetLayout texture{nullptr};
    // The draw's GpuObject as a uniform block, a dynamic offset per draw (lights past
    // HW_VARYING_LIGHTS); used only by variants with that many lights.
    ::vk::raii::DescriptorSetLayout object{nullptr};
    ::vk::raii::PipelineLayout pipeline{nullptr};
};
ForwardLayouts createForwardLayouts(const vk::Context& context, const ForwardShading& shading);
// The bindings of the specialized pipelines' HW_SET_OBJECT: the slots' uniform block, dynamic.
std::vector<::vk::DescriptorSetLayoutBinding> forwardObjectBindings();

// One forward pipeline of `shading` (its vertex input) from its vertex and (specialized)
// fragment modules, through the
// context's pipeline cache unless `withCache` is false (a worker thread: the cache must be
// externally synchronized).
::vk::raii::Pipeline createForwardPipeline(const vk::Context& context,
                                           const ForwardShading& shading,
                                           const ::vk::raii::PipelineLayout& layout,
                                           const ::vk::raii::ShaderModule& vertex,
                                           const ::vk::raii::ShaderModule& fragment,
                                           const ForwardTargets& targets, bool withCache = true);

// The variant's constants as SPIR-V bit patterns, one per constant_id of forward.frag.
std::vector<shader::SpecValue> specValues(const ForwardVariant& variant);

class SceneResources;
class FrameInputs;
struct PipelineKey;

// One draw of a frame: recorded as it stands, so that it never outlives what it points to
// (the pipelines and texture sets of SceneResources).
struct ForwardDraw {
    int object = 0;
    const ::vk::raii::Pipeline* pipeline = nullptr;
    const ::vk::raii::DescriptorSet* textureSet = nullptr; // null without
    int vertexCount = 0;                    // the clipped polygon's corners, drawn as a strip
    bool objectBlock = false;               // binds HW_SET_OBJECT at the object's offset
    std::optional<gpu::GpuUberObject> push; // the draw's push constants, where the shading has
};

// The forward pass for one set of settings (materials, lights, encoding, attachment formats):
// which pipeline and texture set each object draws with. It owns no device objects: building
// one looks its pipelines up in the scene resources, which compile a variant only on first use.
class ForwardPass {
  public:
    ForwardPass(SceneResources& resources, const scene::Scene& scene, const ForwardTargets& targets,
                const ForwardOptions& options, scene::TextureDecode decode);

    // The pipelines a pass of these settings draws with, one per drawable object, compiling
    // none and uploading no texture (what a window queues for the background).
    static std::vector<PipelineKey> pipelineKeys(SceneResources& resources,
                                                 const scene::Scene& scene,
                                                 const ForwardTargets& targets,
                                                 const ForwardOptions& options,
                                                 scene::TextureDecode decode);

    // Rewrites slot `slot` of `inputs` (the frame block, the objects, the draws) for `gpuScene`,
    // `scene` seen from its camera. The caller makes sure the device is done with the slot.
    void update(FrameInputs& inputs, int slot, const scene::Scene& scene,
                const GpuScene& gpuScene) const;

    // Binds and draws slot `slot` of `inputs`; the caller begins and ends rendering.
    // `scissor` limits the draws to a part of the image (a split view's half); none: all of it.
    void record(const ::vk::raii::CommandBuffer& cmd, const FrameInputs& inputs, int slot,
                ::vk::Extent2D extent, const ::vk::Rect2D* scissor = nullptr) const;

    // One line per pipeline variant this pass draws with.
    std::vector<std::string> describe() const;

  private:
    // What a frame's draw of object k uses that no camera changes.
    struct ObjectDraw {
        const ::vk::raii::Pipeline* pipeline = nullptr; // null: never drawn
        const ::vk::raii::DescriptorSet* textureSet = nullptr;
    };
    const ForwardShading* shading_;
    const ForwardLayouts* layouts_;
    ForwardOptions options_;
    std::vector<ObjectDraw> objects_;
    std::vector<int> textureModes_;  // each object's (shading::kTexture*), beside objects_
    std::size_t objectBindings_ = 0; // the shading's dynamic blocks, an offset each a draw
    std::map<ForwardVariant, const ::vk::raii::Pipeline*> variants_; // for describe()
};

// The variant object k of the scene needs.
ForwardVariant variantOf(const scene::Scene& scene, int object, int textureMode,
                         const ForwardOptions& options, bool writeLinear);

} // namespace halfway::render
