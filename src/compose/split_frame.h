// The window's split view as one frame in a caller's image: two live renderers over shared
// scene resources, each drawing its own columns, and the divider between them; or, in the
// difference mode, the left half and the heat map of both sides' codes in place of the right.
#pragma once

#include <array>
#include <memory>
#include <optional>
#include <vector>

#include "compose/split_image.h"
#include "render/live_renderer.h"
#include "scene/scene.h"
#include "vk/commands.h"
#include "vk/context.h"
#include "vk/resources.h"

namespace halfway::compose {

enum class SplitMode { Halves, Difference };

// One side's settings: its scene (materials, lights, camera) and its output encoding.
struct SideSettings {
    scene::Scene scene;
    scene::ResolvedOutput output;
};

class SplitFrame {
  public:
    // `shading`: each side's forward shading (the specialized variants, the uber, a learner's).
    // Only the frame inputs are each side's own: the textures and pipelines are `resources`'.
    SplitFrame(const vk::Context& context, std::shared_ptr<render::SceneResources> resources,
               std::array<render::ShadingChoice, 2> shading, int framesInFlight);

    // Side `side` draws with `shading` from the next prepare() on (a learner's shader saved
    // again): its renderer is built anew, after the frames in flight.
    void setShading(int side, const render::ShadingChoice& shading);
    const render::ShadingChoice& shading(int side) const { return halves_[side].shading; }

    // Side `side`'s settings changed: the next prepare() configures its renderer again.
    void invalidate(int side) { halves_[side].stale = true; }
    // Frames of `mode` into UNORM images of `format` and `extent` from now on. Where anything
    // is stale (a side's settings, the mode, the images), rebuilds it, a side's renderer
    // configured for `sides`' settings; it waits for the device first only when a frame was
    // recorded since the last rebuild (a split view prepared ahead waits for nothing).
    void prepare(const std::array<SideSettings, 2>& sides, SplitMode mode, ::vk::Format format,
                 ::vk::Extent2D extent);
    // Queues for the scene resources' worker what the sides of `sides` draw with in images of
    // `format` and `extent`, and returns whether all of it is compiled: a prepare() for them
    // then compiles nothing on the calling thread.
    bool request(const std::array<SideSettings, 2>& sides, ::vk::Format format,
                 ::vk::Extent2D extent);
    // Records the composed frame into `target` (in vk::ImageState::Acquired): side i seen as
    // `scenes[i]` in its columns, the divider in `divider`'s; leaves it in `after`. After
    // prepare(), once slot `slot` is free. The difference mode renders both sides whole, waits
    // for them and draws the map on the CPU first: a stall, acceptable for a view one looks at.
    void record(const ::vk::raii::CommandBuffer& cmd, const render::ColorTarget& target,
                vk::ImageState after, int slot, const std::array<scene::Scene, 2>& scenes,
                Columns divider);

    ::vk::Extent2D extent() const { return extent_; }
    // The largest code difference of the last difference frame.
    int differenceMax() const { return differenceMax_; }

  private:
    // One side: its renderer and, for an `srgb` side (or either in the difference mode), an
    // image of its own it draws into: the caller's image is UNORM so that the other side's
    // codes are stored as written, and an sRGB side's columns are copied from there, bits as
    // they are. In the difference mode each side's whole frame is read back into `codes`.
    struct Half {
        std::optional<render::LiveRenderer> renderer;
        render::ShadingChoice shading;
        bool reshade = false; // the renderer is built for `shading` at the next prepare()
        std::optional<vk::Image> image;
        std::optional<vk::Buffer> codes;
        bool stale = true;
    };
    void build(Half& half, const SideSettings& settings);
    // Both sides rendered whole and read back; their heat map (with a scale bar over the right
    // side's columns) written into maps_[slot].
    void drawDifference(int slot, Columns right, const std::array<scene::Scene, 2>& scenes);
    void drawDivider(const ::vk::raii::CommandBuffer& cmd, const render::ColorTarget& target,
                     Columns divider) const;

    const vk::Context& context_;
    std::shared_ptr<render::SceneResources> resources_;
    int framesInFlight_;
    SplitMode mode_ = SplitMode::Halves;
    ::vk::Format format_ = ::vk::Format::eUndefined;
    ::vk::Extent2D extent_{};
    int differenceMax_ = 0;
    bool recorded_ = false; // a frame recorded since the last wait for the device
    // Nothing here is in use once destroyed: the window waits for the device first.
    Half halves_[2];
    std::vector<vk::Buffer> maps_; // per frame slot: the heat map shown in the difference mode
};

} // namespace halfway::compose
