// The forward pass's shadings: halfway's two, one chosen from --shader (scene::ShaderKind): a
// specialized pipeline per variant (forward.vert, forward.frag), or the uber baseline's one
// pipeline whose switches are runtime values (uber.vert, uber.frag); and a learner's, from GLSL
// files (render/file_shading.h). What differs between them is here; the pass, its inputs and the
// scene resources ask the shading and never test which one it is.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "render/forward_pass.h"
#include "scene/settings.h"
#include "shader/spirv.h"

namespace halfway::render {

// Where the renderer's SPIR-V modules come from, by name (e.g. "forward.frag").
using ModuleSource = std::function<shader::Words(const std::string& name)>;

// The module slots a forward pipeline is made of (render/pipeline_interface.h).
struct ForwardStages {
    std::string_view vertex, fragment;
};

class ForwardShading {
  public:
    virtual ~ForwardShading() = default;
    // The --shader value it stands for; a learner's shading says Specialized (it is specialized
    // per variant too), and is told apart by its identity (PipelineKey holds the shading).
    virtual scene::ShaderKind kind() const = 0;

    // What the layouts are built from: the slots, whether they have HW_SET_OBJECT (the draw's
    // GpuObject at a dynamic offset), and the push constants a draw writes (0: none).
    virtual ForwardStages stages() const = 0;
    virtual bool objectSet() const = 0;
    virtual std::uint32_t pushConstantSize() const = 0;
    // Whether the attachments need depth when `visible` quads can be seen.
    virtual bool needsDepth(std::size_t visible) const = 0;
    // Whether every object gets a texture set (an untextured one samples a 1×1 white texture).
    virtual bool texturesEveryObject() const = 0;
    // The bindings of descriptor set `set` (HW_SET_*): by default those the slots of stages()
    // declare, HW_SET_OBJECT's as dynamic uniform blocks.
    virtual std::vector<::vk::DescriptorSetLayoutBinding> setBindings(std::uint32_t set) const;

    // Each object's share of FrameInputs' object buffer (GpuObject by default), and the dynamic
    // uniform blocks of HW_SET_OBJECT within it.
    struct ObjectBinding {
        std::uint32_t binding = 0;
        std::size_t offset = 0, size = 0;
    };
    virtual std::size_t objectBlockSize() const;
    virtual std::vector<ObjectBinding> objectBindings() const;
    // Writes every object's share of the object buffer for a frame of `gpuScene`;
    // `textureModes`: how each object's texture is read (shading::kTexture*).
    virtual void writeObjects(void* objects, const scene::Scene& scene, const GpuScene& gpuScene,
                              const ForwardOptions& options,
                              std::span<const int> textureModes) const;
    // A vertex buffer: bytes per vertex (0: none, the vertex stage reads the object buffer), its
    // attributes, and a frame's vertices: HW_MAX_POLYGON per object, in scene order.
    virtual std::uint32_t vertexStride() const { return 0; }
    virtual std::vector<::vk::VertexInputAttributeDescription> vertexAttributes() const {
        return {};
    }
    virtual void writeVertices(void*, const scene::Scene&, const GpuScene&) const {}

    // The variant object k's pipeline is built for (its key's variant).
    virtual ForwardVariant variant(const scene::Scene& scene, int object, int textureMode,
                                   const ForwardOptions& options, bool writeLinear) const = 0;
    // The vertex and fragment modules of a variant, specialized.
    virtual std::pair<shader::Words, shader::Words>
    modules(const ModuleSource& source, const ForwardVariant& variant) const = 0;

    // The frame block (HW_BINDING_FRAME): its size, and its contents for `scene` from its camera.
    virtual std::size_t frameBlockSize() const = 0;
    virtual void writeFrame(void* block, const scene::Scene& scene, const GpuScene& gpuScene,
                            const ForwardOptions& options) const = 0;
    // What a draw of object `draw.object` carries of its own: its object block, push constants.
    virtual void fillDraw(ForwardDraw& draw, const scene::Scene& scene, int textureMode) const = 0;

    // The pipeline of a variant, for --verbose ("pipeline forward: ...") and for the compile log.
    virtual std::string describe(const ForwardVariant& variant) const = 0;
    virtual std::string describeKey(const ForwardVariant& variant,
                                    const ForwardTargets& targets) const = 0;
};

// The shading of `kind`: one instance each, for the program's lifetime.
const ForwardShading& forwardShading(scene::ShaderKind kind);

// Which shading a renderer draws with: --shader's, or a learner's (render/file_shading.h), which
// it then keeps alive.
struct ShadingChoice {
    ShadingChoice(scene::ShaderKind kind = scene::ShaderKind::Specialized,
                  std::shared_ptr<const ForwardShading> file = nullptr)
        : kind(kind), file(std::move(file)) {}
    scene::ShaderKind kind;
    std::shared_ptr<const ForwardShading> file;
    const ForwardShading& shading() const { return file ? *file : forwardShading(kind); }
    bool operator==(const ShadingChoice&) const = default;
};

} // namespace halfway::render
