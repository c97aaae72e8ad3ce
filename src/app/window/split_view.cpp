// The split view's halves: their renderers, the columns each draws, the divider, the keys.
#include "app/window/split_view.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>

#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>

#include "vk/commands.h"

namespace halfway::app {
namespace {

constexpr double kGrab = 6; // pixels either side of the divider's middle that pick it up

// The sRGB format with the same bytes as a UNORM swapchain format: a copy between the two
// moves the codes as they are.
::vk::Format srgbSibling(::vk::Format unorm) {
    return unorm == ::vk::Format::eR8G8B8A8Unorm ? ::vk::Format::eR8G8B8A8Srgb
                                                 : ::vk::Format::eB8G8R8A8Srgb;
}

} // namespace

SplitView::SplitView(const vk::Context& context, std::shared_ptr<render::SceneResources> resources,
                     const Controls& left, Controls right, int framesInFlight)
    : context_(context), right_(std::move(right)), framesInFlight_(framesInFlight) {
    // Only the frame inputs are each half's own: the textures and pipelines are the resources'.
    halves_[0].renderer.emplace(context, resources, left.shader(), framesInFlight);
    halves_[1].renderer.emplace(context, std::move(resources), right_.shader(), framesInFlight);
}

Reaction SplitView::key(int key, Controls& left) {
    if (key == GLFW_KEY_TAB) {
        chosen_ = 1 - active();
        return {};
    }
    if (key == GLFW_KEY_D) {
        difference_ = !difference_;
        halves_[0].stale = halves_[1].stale = true; // each needs its own image now, or not
        return {};
    }
    if (key == GLFW_KEY_R) { // the camera is shared: both sides start over
        Reaction r = left.key(key);
        right_.key(key);
        halves_[0].stale = halves_[1].stale = true;
        r.rebuild = r.swapchain = false; // the window's swapchain stays UNORM
        return r;
    }
    return edit(active(), left, [key](Controls& side) { return side.key(key); });
}

Reaction SplitView::edit(int side, Controls& left,
                         const std::function<Reaction(Controls&)>& change) {
    Reaction r = change(side == 0 ? left : right_);
    halves_[side].stale |= r.rebuild;
    r.rebuild = r.swapchain = false; // the window's swapchain stays UNORM
    return r;
}

void SplitView::pointer(double x, double y, ::vk::Extent2D framebuffer, bool leftButton) {
    const double width = framebuffer.width, middle = std::floor(center_ * width);
    if (leftButton && (dragging_ || std::abs(x - middle) <= kGrab)) {
        dragging_ = true;
        center_ = std::clamp(x / std::max(width, 1.0), 0.0, 1.0);
    } else {
        dragging_ = false;
    }
    if (x < 0 || y < 0 || x >= width || y >= framebuffer.height) return; // not over the window
    if (x != lastX_) chosen_ = -1; // a moved cursor chooses again
    lastX_ = x;
    hovered_ = x < middle ? 0 : 1;
}

Columns SplitView::divider(int width) const {
    return dividerColumns(width, int(std::floor(center_ * width)));
}

void SplitView::build(Half& half, const Controls& controls, ::vk::Format format,
                      ::vk::Extent2D extent) {
    half.image.reset();
    half.codes.reset();
    const bool srgb = scene::implies(controls.output().gamma).srgbAttachment;
    const ::vk::Format target = srgb ? srgbSibling(format) : format;
    if (srgb || difference_) {
        using Usage = ::vk::ImageUsageFlagBits; // TransferDst: compute's codes are copied in
        half.image =
            vk::createImage(context_, {.format = target,
                                       .extent = extent,
                                       .usage = Usage::eColorAttachment | Usage::eTransferSrc |
                                                Usage::eTransferDst});
        vk::submitAndWait(context_, [&](const ::vk::raii::CommandBuffer& cmd) {
            vk::imageBarrier(cmd, *half.image->image, vk::ImageState::Undefined,
                             vk::ImageState::TransferSrc);
        });
    }
    if (difference_)
        half.codes =
            vk::createBuffer(context_, ::vk::DeviceSize(extent.width) * extent.height * 4,
                             ::vk::BufferUsageFlagBits::eTransferDst, vk::MemoryUse::Readback);
    // New settings reuse the shared textures and pipelines; the targets follow the extent.
    half.renderer->configure(
        controls.scene(), {.extent = extent, .targetFormat = target, .output = controls.output()});
    half.stale = false;
}

void SplitView::prepare(const Controls& left, ::vk::Format format, ::vk::Extent2D extent) {
    const bool resized = format != format_ || extent != extent_;
    if (!resized && !halves_[0].stale && !halves_[1].stale) return;
    context_.device.waitIdle(); // the frames in flight still use the old images and targets
    for (int i = 0; i < 2; ++i)
        if (resized || halves_[i].stale) build(halves_[i], i == 0 ? left : right_, format, extent);
    maps_.clear();
    for (int slot = 0; difference_ && slot < framesInFlight_; ++slot)
        maps_.push_back(
            vk::createBuffer(context_, ::vk::DeviceSize(extent.width) * extent.height * 4,
                             ::vk::BufferUsageFlagBits::eTransferSrc, vk::MemoryUse::Upload));
    format_ = format;
    extent_ = extent;
}

void SplitView::record(const ::vk::raii::CommandBuffer& cmd, const render::ColorTarget& target,
                       vk::ImageState after, int slot, const Controls& left) {
    const int width = int(extent_.width);
    const Columns d = divider(width);
    const Columns columns[2] = {{0, d.begin}, {d.end, width}};
    const ::vk::ImageSubresourceLayers color{.aspectMask = ::vk::ImageAspectFlagBits::eColor,
                                             .layerCount = 1};
    // The camera is shared: the right side is seen from the left side's.
    scene::Scene scenes[2] = {left.scene(), right_.scene()};
    scenes[1].camera = scenes[0].camera;
    if (difference_) drawDifference(slot, columns[1], scenes);
    vk::ImageState state = vk::ImageState::Acquired;
    for (int i = 0; i < 2; ++i) {
        Half& half = halves_[i];
        if (columns[i].end <= columns[i].begin) continue; // the divider is at this edge
        const std::uint32_t columnCount = std::uint32_t(columns[i].end - columns[i].begin);
        if (difference_ && i == 1) {
            vk::imageBarrier(cmd, target.image, state, vk::ImageState::TransferDst);
            cmd.copyBufferToImage(
                *maps_[std::size_t(slot)].buffer, target.image,
                ::vk::ImageLayout::eTransferDstOptimal,
                ::vk::BufferImageCopy{.bufferOffset = ::vk::DeviceSize(columns[i].begin) * 4,
                                      .bufferRowLength = extent_.width,
                                      .imageSubresource = color,
                                      .imageOffset = {columns[i].begin, 0, 0},
                                      .imageExtent = {columnCount, extent_.height, 1}});
            vk::imageBarrier(cmd, target.image, vk::ImageState::TransferDst,
                             vk::ImageState::ColorAttachment);
        } else if (!half.image) {
            half.renderer->record(
                cmd, scenes[i], slot,
                {target.image, target.view, state, columns[i].begin, columns[i].end},
                vk::ImageState::ColorAttachment);
        } else {
            const vk::Image& image = *half.image;
            if (!difference_) // else drawDifference() drew the whole frame into it already
                half.renderer->record(cmd, scenes[i], slot,
                                      {*image.image, *image.view, vk::ImageState::TransferSrc,
                                       columns[i].begin, columns[i].end},
                                      vk::ImageState::TransferSrc);
            vk::imageBarrier(cmd, target.image, state, vk::ImageState::TransferDst);
            const ::vk::Offset3D offset{columns[i].begin, 0, 0};
            cmd.copyImage(*image.image, ::vk::ImageLayout::eTransferSrcOptimal, target.image,
                          ::vk::ImageLayout::eTransferDstOptimal,
                          ::vk::ImageCopy{.srcSubresource = color,
                                          .srcOffset = offset,
                                          .dstSubresource = color,
                                          .dstOffset = offset,
                                          .extent = {columnCount, extent_.height, 1}});
            vk::imageBarrier(cmd, target.image, vk::ImageState::TransferDst,
                             vk::ImageState::ColorAttachment);
        }
        state = vk::ImageState::ColorAttachment;
    }
    if (state != vk::ImageState::ColorAttachment)
        vk::imageBarrier(cmd, target.image, state, vk::ImageState::ColorAttachment);
    if (d.end > d.begin) { // dark edges, a light middle: as drawDivider() paints it
        const ::vk::RenderingAttachmentInfo attachment{
            .imageView = target.view,
            .imageLayout = ::vk::ImageLayout::eColorAttachmentOptimal,
            .loadOp = ::vk::AttachmentLoadOp::eLoad,
            .storeOp = ::vk::AttachmentStoreOp::eStore};
        const ::vk::Rect2D area{.offset = {d.begin, 0},
                                .extent = {std::uint32_t(d.end - d.begin), extent_.height}};
        cmd.beginRendering({.renderArea = area,
                            .layerCount = 1,
                            .colorAttachmentCount = 1,
                            .pColorAttachments = &attachment});
        for (int x = d.begin; x < d.end; ++x) {
            const float value = x == d.begin || x == d.end - 1 ? 0.0f : 230.0f / 255;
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
    vk::imageBarrier(cmd, target.image, vk::ImageState::ColorAttachment, after);
}

void SplitView::drawDifference(int slot, Columns right, const scene::Scene (&scenes)[2]) {
    const ::vk::Extent2D e = extent_;
    vk::submitAndWait(context_, [&](const ::vk::raii::CommandBuffer& cmd) {
        for (int i = 0; i < 2; ++i) {
            Half& half = halves_[i];
            const vk::Image& image = *half.image;
            half.renderer->record(cmd, scenes[i], slot,
                                  {*image.image, *image.view, vk::ImageState::TransferSrc},
                                  vk::ImageState::TransferSrc);
            cmd.copyImageToBuffer(
                *image.image, ::vk::ImageLayout::eTransferSrcOptimal, *half.codes->buffer,
                ::vk::BufferImageCopy{
                    .imageSubresource = {.aspectMask = ::vk::ImageAspectFlagBits::eColor,
                                         .layerCount = 1},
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

std::string SplitView::title(const Controls& left, double frameMs) const {
    const int side = active();
    char ms[32];
    std::snprintf(ms, sizeof ms, " | %.2f ms", frameMs);
    const std::string right =
        difference_ ? " (showing |left - right|, max " + std::to_string(differenceMax_) + " codes)"
                    : "";
    return std::string("halfway - ") + (side == 0 ? "*" : "") + "left: " + left.describe() +
           " || " + (side == 1 ? "*" : "") + "right: " + right_.describe() + right + ms;
}

} // namespace halfway::app
