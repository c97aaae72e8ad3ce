// What a frame draws into (FrameTargets: attachments, compute's intermediate and pass, readback
// buffers, built once per extent and formats) and where it ends (a caller's image or the
// targets' own), with what a scene's settings make of them: the spec, the formats, the forward
// pass's options.
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <optional>
#include <variant>

#include "image/image.h"
#include "render/forward_pass.h"
#include "render/gamma_pass.h"
#include "render/scene_resources.h"
#include "scene/scene.h"
#include "vk/commands.h"
#include "vk/context.h"
#include "vk/resources.h"

namespace halfway::render {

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
    // The same image seen in the other encoding (sRGB for a UNORM view, UNORM for an sRGB one),
    // where the caller's images have both views (LiveSettings::eitherEncoding); else null.
    ::vk::ImageView siblingView{};
};

// Where a frame ends, headless: the targets' own display image, read back to the host when
// `readDisplay` (compute's codes are written into host-visible memory).
struct OwnImage {
    bool readDisplay = false;
    bool operator==(const OwnImage&) const = default;
};
// Where a frame ends in a window: a caller's image of `format` (a swapchain's); compute's codes
// go through a device-local buffer and are copied in.
struct CallerImage {
    ::vk::Format format = ::vk::Format::eUndefined;
    bool operator==(const CallerImage&) const = default;
};
using Destination = std::variant<OwnImage, CallerImage>;

// What the targets are built for; a change of any of it rebuilds them, nothing else does.
struct TargetSpec {
    ::vk::Extent2D extent{};
    ForwardTargets formats;
    scene::GammaMode gamma = scene::GammaMode::Srgb; // compute adds the intermediate and pass
    std::int32_t transfer = 0;                       // the display encoding's curve
    double gammaValue = 2.2;
    Destination destination;
    bool operator==(const TargetSpec&) const = default;
};

// The attachments, compute's intermediate and pass, and the readback buffers of one spec.
struct FrameTargets {
    // `radiance`: targets of the same extent whose radiance attachment and readback these take
    // over rather than make anew (a window's screenshot targets, built again for new settings:
    // their pages are written already); it is left without them.
    FrameTargets(const vk::Context& context, SceneResources& resources, const scene::Scene& scene,
                 const TargetSpec& spec, FrameTargets* radiance = nullptr);
    // The clear values of `scene`'s background under the spec's encoding.
    void clearTo(const scene::Scene& scene);
    TargetSpec spec;
    ::vk::ClearColorValue displayClear;
    ::vk::ClearColorValue linearClear;
    // Members in creation order; destruction runs bottom-up.
    // The forward pass's location 0 when it is not the caller's target: the headless display
    // image, or compute's linear intermediate.
    std::optional<vk::Image> display;
    vk::ImageState displayRest = vk::ImageState::ColorAttachment; // where a frame leaves it
    std::optional<vk::Image> linear;
    std::optional<vk::Image> depth;
    std::optional<vk::Buffer> codes; // compute's codes, written by the gamma pass
    std::optional<vk::Buffer> displayReadback;
    // Shared with the LinearReadback handles of the frames it holds (a screenshot's EXR, read
    // on another thread); renewLinearReadback() before a frame writes it again.
    std::shared_ptr<vk::Buffer> linearReadback;
    // The rows of the radiance attachment and readback whose memory a frame has written (a live
    // renderer writes a spare's ahead of its first frame).
    std::uint32_t linearRowsWritten = 0;
    // The same for the images of their own that a frame draws into (compute's intermediate, the
    // depth buffer), always new.
    std::uint32_t ownRowsWritten = 0;
    std::optional<GammaPass> gamma;

    // Gives the targets a readback of their own where a handle still holds theirs: a frame
    // writing into it would change what that handle reads.
    void renewLinearReadback(const vk::Context& context);
};

// The radiance one frame read back, kept for as long as the handle lives (the targets it came
// from may be rebuilt or destroyed meanwhile): read() copies it into an image, on any thread,
// once that frame is done.
struct LinearReadback {
    std::shared_ptr<const vk::Buffer> buffer; // null: none kept
    int width = 0, height = 0;
    explicit operator bool() const { return bool(buffer); }
    image::ImageF read() const;
    // The radiance at one pixel: reads 16 bytes.
    std::array<float, 3> at(int x, int y) const;
};

// The format of the display attachment of a gamma mode (compute: the intermediate's).
::vk::Format displayFormat(const scene::ResolvedOutput& output);

// The forward pass's options for a scene and output.
ForwardOptions forwardOptions(const scene::Scene& scene, const scene::ResolvedOutput& output,
                              const ForwardShading& shading);
// The spec of targets of `formats` for `output` at `extent`, ending in `destination`.
TargetSpec targetSpec(const scene::ResolvedOutput& output, ::vk::Extent2D extent,
                      const ForwardTargets& formats, const Destination& destination);
// The gamma pass's variant for targets of `spec`; none without a compute pass.
std::optional<GammaVariant> gammaVariantOf(const vk::Context& context, const TargetSpec& spec);
// The radiance the last frame read back into `t`, as a handle (empty where it keeps none).
LinearReadback linearReadback(const FrameTargets& t);
// ... and copied into an image (zeros where it keeps none).
image::ImageF readLinear(const FrameTargets& t);

} // namespace halfway::render
