// The headless frame of a scene over its three lifetimes: SceneResources (once per scene file),
// FrameInputs (written once) and FrameTargets (its own display image); the commands are recorded
// once, and each frame is timed by its timestamps.
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "image/image.h"
#include "render/forward_pass.h"
#include "render/forward_shading.h"
#include "render/frame_inputs.h"
#include "render/frame_targets.h"
#include "render/gpu_scene.h"
#include "render/scene_resources.h"
#include "scene/scene.h"
#include "vk/context.h"

namespace halfway::render {

struct RenderSettings {
    int width = 1280, height = 720;
    scene::ResolvedOutput output;
    bool readDisplay = false; // read the 8-bit display image back (--png)
    bool readLinear = false;  // render and read back float32 radiance (--exr)
    scene::ShaderKind shader = scene::ShaderKind::Specialized; // --shader (forward_shading.h)
    // A learner's shading (--fragment, --vertex: render/file_shading.h) instead of --shader's.
    std::shared_ptr<const ForwardShading> file;
    const ForwardShading& shading() const { return file ? *file : forwardShading(shader); }
};

// Milliseconds per frame; a pass the frame does not have stays empty.
struct FrameTimes {
    std::vector<double> gpu, wall, scene, gamma, readback;
};

struct RenderOutput {
    image::Image8 display; // RGBA8 display codes, when readDisplay
    image::ImageF linear;  // RGBA float32 radiance, when readLinear
    FrameTimes times;
};

// The headless frame of one scene and settings.
class Renderer {
  public:
    Renderer(const vk::Context& context, const scene::Scene& scene, const RenderSettings& settings,
             ModuleSource modules = {});
    // Over shared scene resources (a SceneResourcesCache's) that serve `scene`: textures and
    // pipelines already there are reused, and what this renderer builds stays for the next.
    Renderer(const vk::Context& context, std::shared_ptr<SceneResources> resources,
             const scene::Scene& scene, const RenderSettings& settings);
    ~Renderer();

    // One warm-up frame, then `frames` timed frames; the images are the last frame's.
    RenderOutput render(int frames);
    // What the scene needed: pipeline variants, images, passes (for --verbose).
    std::vector<std::string> describe() const;

  private:
    const vk::Context& context_;
    RenderSettings settings_;
    scene::Scene scene_;
    GpuScene gpuScene_;
    // Members in creation order; destruction runs bottom-up.
    std::shared_ptr<SceneResources> resources_;
    std::optional<ForwardPass> pass_;
    std::optional<FrameInputs> inputs_;
    std::optional<FrameTargets> targets_;
    ::vk::raii::QueryPool timestamps_{nullptr};
    std::vector<::vk::raii::CommandBuffer> commands_;
    ::vk::raii::Fence fence_{nullptr};
};

} // namespace halfway::render
