// The split view's frame: each side's renderer into its columns (through an image of its own
// where it must be), the difference map uploaded from the CPU, the divider cleared over them.
#include "compose/split_frame.h"

#include <algorithm>

namespace halfway::compose {
namespace {

// The sRGB format with the same bytes as a UNORM format: a copy between the two moves the
// codes as they are.
::vk::Format srgbSibling(::vk::Format unorm) {
    return unorm == ::vk::Format::eR8G8B8A8Unorm ? ::vk::Format::eR8G8B8A8Srgb
                                                 : ::vk::Format::eB8G8R8A8Srgb;
}

// What a side draws into where the caller's images are UNORM of `format`: its own sRGB image for
// an sRGB side, else the caller's.
::vk::Format sideFormat(::vk::Format format, const SideSettings& settings) {
    return scene::implies(settings.output.gamma).srgbAttachment ? srgbSibling(format) : format;
}

constexpr ::vk::ImageSubresourceLayers kColor{.aspectMask = ::vk::ImageAspectFlagBits::eColor,
                                              .layerCount = 1};

} // namespace

SplitFrame::SplitFrame(const vk::Context& context,
                       std::shared_ptr<render::SceneResources> resources,
                       std::array<render::ShadingChoice, 2> shading, int framesInFlight)
    : context_(context), resources_(resources), framesInFlight_(framesInFlight) {
    for (int i = 0; i < 2; ++i) {
        halves_[i].shading = shading[std::size_t(i)];
        halves_[i].renderer.emplace(context, resources, shading[std::size_t(i)], framesInFlight);
    }
}

void SplitFrame::setShading(int side, const render::ShadingChoice& shading) {
    Half& half = halves_[side];
    if (half.shading == shading) return;
    half.shading = shading;
    half.reshade = true;
    half.stale = true;
}

void SplitFrame::build(Half& half, const SideSettings& settings) {
    half.image.reset();
    half.codes.reset();
    const bool difference = mode_ == SplitMode::Difference;
    const ::vk::Format target = sideFormat(format_, settings);
    if (target != format_ || difference) {
        using Usage = ::vk::ImageUsageFlagBits; // TransferDst: compute's codes are copied in
        half.image =
            vk::createImage(context_, {.format = target,
                                       .extent = extent_,
                                       .usage = Usage::eColorAttachment | Usage::eTransferSrc |
                                                Usage::eTransferDst});
        vk::submitAndWait(context_, [&](const ::vk::raii::CommandBuffer& cmd) {
            vk::imageBarrier(cmd, *half.image->image, vk::ImageState::Undefined,
                             vk::ImageState::TransferSrc);
        });
    }
    if (difference)
        half.codes =
            vk::createBuffer(context_, ::vk::DeviceSize(extent_.width) * extent_.height * 4,
                             ::vk::BufferUsageFlagBits::eTransferDst, vk::MemoryUse::Readback);
    // New settings reuse the shared textures and pipelines; the targets follow the extent.
    half.renderer->configure(
        settings.scene, {.extent = extent_, .targetFormat = target, .output = settings.output});
    half.stale = false;
}

bool SplitFrame::request(const std::array<SideSettings, 2>& sides, ::vk::Format format,
                         ::vk::Extent2D extent) {
    bool ready = true;
    for (int i = 0; i < 2; ++i) {
        const SideSettings& side = sides[std::size_t(i)];
        // A side whose shading changed gets its renderer in prepare(), which compiles for it.
        if (!halves_[i].reshade)
            ready =
                halves_[i].renderer->request(side.scene, {.extent = extent,
                                                          .targetFormat = sideFormat(format, side),
                                                          .output = side.output}) &&
                ready;
    }
    return ready;
}

void SplitFrame::prepare(const std::array<SideSettings, 2>& sides, SplitMode mode,
                         ::vk::Format format, ::vk::Extent2D extent) {
    const bool resized = format != format_ || extent != extent_ || mode != mode_;
    if (!resized && !halves_[0].stale && !halves_[1].stale) return;
    if (recorded_) context_.device.waitIdle(); // the frames in flight use the old images
    recorded_ = false;
    format_ = format;
    extent_ = extent;
    mode_ = mode; // each side needs an image of its own in the difference mode, or not
    for (int i = 0; i < 2; ++i) {
        Half& half = halves_[i];
        if (half.reshade)
            half.renderer.emplace(context_, resources_, half.shading, framesInFlight_);
        half.reshade = false;
        if (resized || half.stale) build(half, sides[std::size_t(i)]);
    }
    maps_.clear();
    for (int slot = 0; mode_ == SplitMode::Difference && slot < framesInFlight_; ++slot)
        maps_.push_back(
            vk::createBuffer(context_, ::vk::DeviceSize(extent.width) * extent.height * 4,
                             ::vk::BufferUsageFlagBits::eTransferSrc, vk::MemoryUse::Upload));
}

void SplitFrame::record(const ::vk::raii::CommandBuffer& cmd, const render::ColorTarget& target,
                        vk::ImageState after, int slot, const std::array<scene::Scene, 2>& scenes,
                        Columns divider) {
    recorded_ = true;
    const int width = int(extent_.width);
    const bool difference = mode_ == SplitMode::Difference;
    const Columns columns[2] = {{0, divider.begin}, {divider.end, width}};
    if (difference) drawDifference(slot, columns[1], scenes);
    vk::ImageState state = vk::ImageState::Acquired;
    for (int i = 0; i < 2; ++i) {
        Half& half = halves_[i];
        const Columns c = columns[i];
        if (c.end <= c.begin) continue; // the divider is at this edge
        const std::uint32_t columnCount = std::uint32_t(c.end - c.begin);
        const scene::Scene& scene = scenes[std::size_t(i)];
        if (difference && i == 1) {
            vk::imageBarrier(cmd, target.image, state, vk::ImageState::TransferDst);
            cmd.copyBufferToImage(
                *maps_[std::size_t(slot)].buffer, target.image,
                ::vk::ImageLayout::eTransferDstOptimal,
                ::vk::BufferImageCopy{.bufferOffset = ::vk::DeviceSize(c.begin) * 4,
                                      .bufferRowLength = extent_.width,
                                      .imageSubresource = kColor,
                                      .imageOffset = {c.begin, 0, 0},
                                      .imageExtent = {columnCount, extent_.height, 1}});
            vk::imageBarrier(cmd, target.image, vk::ImageState::TransferDst,
                             vk::ImageState::ColorAttachment);
        } else if (!half.image) {
            half.renderer->record(cmd, scene, slot,
                                  {target.image, target.view, state, c.begin, c.end},
                                  vk::ImageState::ColorAttachment);
        } else {
            const vk::Image& image = *half.image;
            if (!difference) // else drawDifference() drew the whole frame into it already
                half.renderer->record(
                    cmd, scene, slot,
                    {*image.image, *image.view, vk::ImageState::TransferSrc, c.begin, c.end},
                    vk::ImageState::TransferSrc);
            vk::imageBarrier(cmd, target.image, state, vk::ImageState::TransferDst);
            const ::vk::Offset3D offset{c.begin, 0, 0};
            cmd.copyImage(*image.image, ::vk::ImageLayout::eTransferSrcOptimal, target.image,
                          ::vk::ImageLayout::eTransferDstOptimal,
                          ::vk::ImageCopy{.srcSubresource = kColor,
                                          .srcOffset = offset,
                                          .dstSubresource = kColor,
                                          .dstOffset = offset,
                                          .extent = {columnCount, extent_.height, 1}});
            vk::imageBarrier(cmd, target.image, vk::ImageState::TransferDst,
                             vk::ImageState::ColorAttachment);
        }
        state = vk::ImageState::ColorAttachment;
    }
    if (state != vk::ImageState::ColorAttachment)
        vk::imageBarrier(cmd, target.image, state, vk::ImageState::ColorAttachment);
    if (divider.end > divider.begin) drawDivider(cmd, target, divider);
    vk::imageBarrier(cmd, target.image, vk::ImageState::ColorAttachment, after);
}

// One clear per column, each its dividerShade(): the divider the CPU's images paint.
void SplitFrame::drawDivider(const ::vk::raii::CommandBuffer& cmd,
                             const render::ColorTarget& target, Columns divider) const {
    const ::vk::RenderingAttachmentInfo attachment{.imageView = target.view,
                                                   .imageLayout =
                                                       ::vk::ImageLayout::eColorAttachmentOptimal,
                                                   .loadOp = ::vk::AttachmentLoadOp::eLoad,
                                                   .storeOp = ::vk::AttachmentStoreOp::eStore};
    const ::vk::Rect2D area{.offset = {divider.begin, 0},
                            .extent = {std::uint32_t(divider.end - divider.begin), extent_.height}};
    cmd.beginRendering({.renderArea = area,
                        .layerCount = 1,
                        .colorAttachmentCount = 1,
                        .pColorAttachments = &attachment});
    for (int x = divider.begin; x < divider.end; ++x) {
        const float value = float(dividerShade(divider, x)) / 255;
        const ::vk::ClearColorValue clear{.float32 =
                                              std::array<float, 4>{value, value, value, 1.0f}};
        cmd.clearAttachments(
            ::vk::ClearAttachment{.aspectMask = ::vk::ImageAspectFlagBits::eColor,
                                  .colorAttachment = 0,
                                  .clearValue = {.color = clear}},
            ::vk::ClearRect{.rect = {.offset = {x, 0}, .extent = {1, extent_.height}},
                            .layerCount = 1});
    }
    cmd.endRendering();
}

void SplitFrame::drawDifference(int slot, Columns right,
                                const std::array<scene::Scene, 2>& scenes) {
    const ::vk::Extent2D e = extent_;
    vk::submitAndWait(context_, [&](const ::vk::raii::CommandBuffer& cmd) {
        for (int i = 0; i < 2; ++i) {
            Half& half = halves_[i];
            const vk::Image& image = *half.image;
            half.renderer->record(cmd, scenes[std::size_t(i)], slot,
                                  {*image.image, *image.view, vk::ImageState::TransferSrc},
                                  vk::ImageState::TransferSrc);
            cmd.copyImageToBuffer(*image.image, ::vk::ImageLayout::eTransferSrcOptimal,
                                  *half.codes->buffer,
                                  ::vk::BufferImageCopy{.imageSubresource = kColor,
                                                        .imageExtent = {e.width, e.height, 1}});
        }
        vk::memoryBarrier(cmd, vk::MemoryState::TransferWrite, vk::MemoryState::HostRead);
    });
    const std::size_t bytes = std::size_t(e.width) * e.height * 4;
    image::Image8 sides[2];
    for (int i = 0; i < 2; ++i) {
        const auto* codes = static_cast<const std::uint8_t*>(halves_[i].codes->mapped);
        sides[i] = {int(e.width), int(e.height), std::vector<std::uint8_t>(codes, codes + bytes)};
    }
    // Both sides store B, G, R (or R, G, B) alike: the largest difference is the same.
    const CodeDifference difference = codeDifference(sides[0], sides[1]);
    differenceMax_ = difference.max;
    image::Image8 map = differenceMap(difference);
    map.height = int(e.height); // the scale bar goes over the half's bottom rows instead
    map.rgba.resize(bytes);
    if (int(e.height) >= kScaleBarHeight)
        drawScaleBar(map, right.begin, right.end, int(e.height) - kScaleBarHeight, difference.max);
    auto* out = static_cast<std::uint8_t*>(maps_[std::size_t(slot)].mapped);
    const bool bgra = format_ != ::vk::Format::eR8G8B8A8Unorm;
    for (std::size_t p = 0; p < bytes; p += 4)
        for (int c = 0; c < 4; ++c)
            out[p + c] = map.rgba[p + (bgra && c < 3 ? 2 - c : c)];
}

} // namespace halfway::compose
