// A scene made ready to render headless: its textures, passes, attachments and readback, and
// the frame loop with GPU timestamps. The window presents what this produces.
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "image/image.h"
#include "render/forward_pass.h"
#include "render/gpu_scene.h"
#include "render/textures.h"
#include "scene/scene.h"
#include "vk/context.h"

namespace halfway::render {

struct RenderSettings {
    int width = 1280, height = 720;
    scene::ResolvedOutput output;
    bool readDisplay = false; // read the 8-bit display image back (--png)
    bool readLinear = false;  // render and read back float32 radiance (--exr)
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

class Renderer {
  public:
    Renderer(const vk::Context& context, const scene::Scene& scene, const RenderSettings& settings);
    ~Renderer();

    // One warm-up frame, then `frames` timed frames; the images are the last frame's.
    RenderOutput render(int frames);

    // What the scene needed: pipeline variants, images, passes (for --verbose).
    std::vector<std::string> describe() const;

  private:
    struct Targets;
    const vk::Context& context_;
    RenderSettings settings_;
    GpuScene gpuScene_;
    std::unique_ptr<Targets> targets_;
};

// The format of the display attachment of a gamma mode (compute: the intermediate's).
::vk::Format displayFormat(const scene::ResolvedOutput& output);

} // namespace halfway::render
