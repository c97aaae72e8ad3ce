// The forward pass: one draw per visible quad, through the pipeline variants the scene needs.
#pragma once

#include <compare>
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "render/gpu_scene.h"
#include "render/textures.h"
#include "shader/spirv.h"
#include "vk/resources.h"

namespace halfway::render {

// The fragment shader's specialization data: one member per constant_id of forward.frag
// (shaders/shading.h, HW_SPEC_*), in that order.
struct ForwardVariant {
    std::int32_t specularModel = 0;
    std::int32_t lightCount = 0;
    std::int32_t attenuation = 0;
    std::int32_t encode = 0;
    std::int32_t transfer = 0;
    std::int32_t texture = 0;
    VkBool32 writeLinear = VK_FALSE;
    std::int32_t exponent = 0; // the shininess when it is an integer in [1, kMaxIntegerExponent]
    VkBool32 specularAlbedo = VK_FALSE;
    float minDistance2 = 1e-4f; // min_light_distance²
    float invMinDistance = 100.0f;
    float gammaValue = 2.2f;
    auto operator<=>(const ForwardVariant&) const = default;
};

// The formats of the pass's attachments.
struct ForwardTargets {
    ::vk::Format display = ::vk::Format::eUndefined;
    bool linear = false; // a float32 radiance attachment at location 1
    bool depth = false;  // D32_SFLOAT, reversed (greater is nearer)
};

inline constexpr ::vk::Format kLinearFormat = ::vk::Format::eR32G32B32A32Sfloat;
inline constexpr ::vk::Format kDepthFormat = ::vk::Format::eD32Sfloat;

// Per-scene choices that are the same for every object.
struct ForwardOptions {
    std::int32_t attenuation = 0;
    std::int32_t encode = 0;
    std::int32_t transfer = 0;
    double minLightDistance = 0.01;
    double gammaValue = 2.2;
    // The uber baseline: uber.vert/uber.frag, one pipeline whose switches are runtime values
    // (gpu_layout.h's GpuUberFrame), instead of a specialized pipeline per variant.
    bool uber = false;
    // Pipelines for every object, not only the visible ones (a camera that moves), and the
    // number of frame slots update() may rewrite while others are in flight.
    bool everyObject = false;
    int framesInFlight = 1;
};

// The forward pipeline's descriptor set layouts (HW_SET_FRAME, HW_SET_TEXTURE) and pipeline
// layout, built from the module slots of render/pipeline_interface.h.
struct ForwardLayouts {
    ::vk::raii::DescriptorSetLayout frame{nullptr};
    ::vk::raii::DescriptorSetLayout texture{nullptr};
    ::vk::raii::PipelineLayout pipeline{nullptr};
};
ForwardLayouts createForwardLayouts(const vk::Context& context, bool uber = false);

// One forward pipeline from its vertex and (specialized) fragment modules.
::vk::raii::Pipeline createForwardPipeline(const vk::Context& context,
                                           const ::vk::raii::PipelineLayout& layout,
                                           const ::vk::raii::ShaderModule& vertex,
                                           const ::vk::raii::ShaderModule& fragment,
                                           const ForwardTargets& targets);

// The variant's constants as SPIR-V bit patterns, one per constant_id of forward.frag.
std::vector<shader::SpecValue> specValues(const ForwardVariant& variant);

class ForwardPass {
  public:
    ForwardPass(const vk::Context& context, const scene::Scene& scene, const GpuScene& gpuScene,
                const TextureSet& textures, const ForwardTargets& targets,
                const ForwardOptions& options);

    // Rewrites frame slot `slot`'s inputs (the frame block, the objects, the draws) for
    // `gpuScene`, the same scene seen from another camera. The caller makes sure the device
    // is done with the slot.
    void update(int slot, const scene::Scene& scene, const GpuScene& gpuScene);

    // Binds and draws slot `slot`; the caller begins and ends rendering.
    // `scissor` limits the draws to a part of the image (a split view's half); none: all of it.
    void record(const ::vk::raii::CommandBuffer& cmd, ::vk::Extent2D extent, int slot,
                const ::vk::Rect2D* scissor = nullptr) const;

    // One line per pipeline variant built.
    std::vector<std::string> describe() const;
    std::size_t pipelineCount() const { return pipelines_.size(); }

  private:
    struct Draw {
        int object;
        const ::vk::raii::Pipeline* pipeline;
        int textureSet;          // index into textureSets_, −1 without
        int vertexCount;         // the clipped polygon's corners, drawn as a strip
        gpu::GpuUberObject uber; // the uber baseline's push constants
    };
    // What a frame's draw of object k uses that no camera changes.
    struct ObjectDraw {
        const ::vk::raii::Pipeline* pipeline = nullptr; // null: never drawn
        int textureSet = -1;
        int textureMode = 0;
    };
    // One frame in flight's inputs: written by the host, read by the device.
    struct FrameInputs {
        vk::Buffer frame;   // GpuFrame (GpuUberFrame for the uber baseline)
        vk::Buffer objects; // GpuObject per scene object
        ::vk::raii::DescriptorSet set{nullptr};
        std::vector<Draw> draws;
    };

    // Members in creation order; destruction runs bottom-up.
    bool uber_ = false;
    ForwardOptions options_;
    ForwardLayouts layouts_;
    ::vk::raii::DescriptorPool descriptorPool_{nullptr};
    std::vector<FrameInputs> frames_;
    std::vector<::vk::raii::DescriptorSet> textureSets_;
    // The uber baseline samples in every draw (a runtime switch skips nothing on a CPU
    // rasterizer), so untextured objects get a 1×1 white texture.
    std::optional<vk::Image> blank_;
    ::vk::raii::Sampler blankSampler_{nullptr};
    std::map<ForwardVariant, ::vk::raii::Pipeline> pipelines_;
    std::vector<ObjectDraw> objects_;
};

// The variant object k of the scene needs.
ForwardVariant variantOf(const scene::Scene& scene, int object, int textureMode,
                         const ForwardOptions& options, bool writeLinear);

} // namespace halfway::render
