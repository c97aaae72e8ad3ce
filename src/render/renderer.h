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
#include "vk/commands.h"
#include "vk/context.h"

namespace halfway::render {

struct RenderSettings {
    int width = 1280, height = 720;
    scene::ResolvedOutput output;
    bool readDisplay = false; // read the 8-bit display image back (--png)
    bool readLinear = false;  // render and read back float32 radiance (--exr)
    bool uber = false;        // the uber baseline (--shader uber): one runtime-switched pipeline
    // Set (a swapchain's B8G8R8A8_SRGB or _UNORM): the frame draws into a caller's image of
    // this format through record(), and owns no display image of its own (except compute's
    // intermediate). It must be an sRGB format for `srgb` and UNORM for the others, so that the
    // codes are encoded exactly once.
    ::vk::Format targetFormat = ::vk::Format::eUndefined;
    // Frames record() may have in flight at once (the window's); each has its own frame
    // inputs, which setCamera() rewrites.
    int framesInFlight = 1;
};

// The caller's image the frame draws its display codes into (a swapchain image).
struct ColorTarget {
    ::vk::Image image;
    ::vk::ImageView view;
    // Where the image is when the frame begins: Acquired (contents discarded), or
    // ColorAttachment to keep what an earlier record() into it drew (a split view's other half).
    vk::ImageState before = vk::ImageState::Acquired;
    // The columns [x0, x1) the frame draws (render area, scissor, copy); the others are left as
    // they are. x1 = 0: the whole width.
    int x0 = 0, x1 = 0;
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

    // Headless (no targetFormat): one warm-up frame, then `frames` timed frames; the images
    // are the last frame's.
    RenderOutput render(int frames);

    // With targetFormat: records one frame into the caller's command buffer. `target` starts
    // in vk::ImageState::Acquired (contents discarded) and is left in `after`. Frames recorded
    // this way may overlap on the queue: each orders itself after the previous frame's use of
    // the images the renderer owns.
    void record(const ::vk::raii::CommandBuffer& cmd, const ColorTarget& target,
                vk::ImageState after, int slot = 0) const;
    // The camera of the frames recorded into slot `slot` from now on: the per-frame data
    // (view-projection, each quad's frame, clipping, visibility) is rewritten, nothing else.
    // With targetFormat only; the caller makes sure the device is done with the slot.
    void setCamera(const scene::Camera& camera, int slot);
    // The radiance of the last finished frame (readLinear only); the caller waits for it.
    image::ImageF linear() const;

    // What the scene needed: pipeline variants, images, passes (for --verbose).
    std::vector<std::string> describe() const;

  private:
    struct Targets;
    // The passes; `target` null draws into the renderer's own display image (headless).
    void recordFrame(const ::vk::raii::CommandBuffer& cmd, const ColorTarget* target,
                     vk::ImageState after, bool stamps, int slot) const;
    const vk::Context& context_;
    RenderSettings settings_;
    scene::Scene scene_;
    GpuScene gpuScene_;
    std::unique_ptr<Targets> targets_;
};

// The format of the display attachment of a gamma mode (compute: the intermediate's).
::vk::Format displayFormat(const scene::ResolvedOutput& output);

} // namespace halfway::render
