// The frame's three recording steps and the timestamps between them.
#include "render/frame_recording.h"

#include <cassert>
#include <vector>

namespace halfway::render {
namespace {

// The columns a frame draws: a caller's [x0, x1) (a split view's half: the other half is
// another renderer's), or the whole extent.
::vk::Rect2D drawnArea(const FrameEnd& end, ::vk::Extent2D extent) {
    const CallerFrame* caller = std::get_if<CallerFrame>(&end);
    if (caller && caller->target.x1 > 0)
        return {.offset = {caller->target.x0, 0},
                .extent = {std::uint32_t(caller->target.x1 - caller->target.x0), extent.height}};
    return {.offset = {0, 0}, .extent = extent};
}

// The forward pass's location 0: the caller's image when no gamma pass comes between, else the
// targets' own display image.
ColorTarget displayAttachment(const FrameTargets& t, const FrameEnd& end) {
    const CallerFrame* caller = std::get_if<CallerFrame>(&end);
    if (caller && !t.gamma) return caller->target;
    return {.image = *t.display->image, .view = *t.display->view, .before = t.displayRest};
}

// The forward pass: the attachments made ready, cleared and drawn.
void recordForward(const ::vk::raii::CommandBuffer& cmd, const FrameTargets& t,
                   const ForwardPass& pass, const FrameInputs& inputs, int slot,
                   const ColorTarget& display, const ::vk::Rect2D& area) {
    vk::imageBarrier(cmd, display.image, display.before, vk::ImageState::ColorAttachment);
    if (t.linear)
        vk::imageBarrier(cmd, *t.linear->image, vk::ImageState::TransferSrc,
                         vk::ImageState::ColorAttachment);
    if (t.depth)
        vk::imageBarrier(cmd, *t.depth->image, vk::ImageState::DepthAttachment,
                         vk::ImageState::DepthAttachment, ::vk::ImageAspectFlagBits::eDepth);
    std::vector<::vk::RenderingAttachmentInfo> colors = {
        {.imageView = display.view,
         .imageLayout = ::vk::ImageLayout::eColorAttachmentOptimal,
         .loadOp = ::vk::AttachmentLoadOp::eClear,
         .storeOp = ::vk::AttachmentStoreOp::eStore,
         .clearValue = {.color = t.displayClear}}};
    if (t.linear)
        colors.push_back({.imageView = *t.linear->view,
                          .imageLayout = ::vk::ImageLayout::eColorAttachmentOptimal,
                          .loadOp = ::vk::AttachmentLoadOp::eClear,
                          .storeOp = ::vk::AttachmentStoreOp::eStore,
                          .clearValue = {.color = t.linearClear}});
    const ::vk::RenderingAttachmentInfo depth{
        .imageView = t.depth ? *t.depth->view : ::vk::ImageView{},
        .imageLayout = ::vk::ImageLayout::eDepthAttachmentOptimal,
        .loadOp = ::vk::AttachmentLoadOp::eClear,
        .storeOp = ::vk::AttachmentStoreOp::eDontCare,
        .clearValue = ::vk::ClearValue{
            .depthStencil = {.depth = 0.0f, .stencil = 0}}}; // reversed depth: 0 is farthest
    cmd.beginRendering({.renderArea = area,
                        .layerCount = 1,
                        .colorAttachmentCount = std::uint32_t(colors.size()),
                        .pColorAttachments = colors.data(),
                        .pDepthAttachment = t.depth ? &depth : nullptr});
    pass.record(cmd, inputs, slot, t.spec.extent, &area);
    cmd.endRendering();
}

// Compute's gamma pass: the intermediate encoded into the codes buffer.
void recordEncode(const ::vk::raii::CommandBuffer& cmd, const FrameTargets& t) {
    vk::imageBarrier(cmd, *t.display->image, vk::ImageState::ColorAttachment,
                     vk::ImageState::ComputeSampled);
    // The previous frame's copy out of the codes must be done before they are rewritten.
    vk::memoryBarrier(cmd, vk::MemoryState::TransferRead, vk::MemoryState::ComputeWrite);
    t.gamma->record(cmd);
}

constexpr ::vk::ImageSubresourceLayers kColorLayer{.aspectMask = ::vk::ImageAspectFlagBits::eColor,
                                                   .mipLevel = 0,
                                                   .baseArrayLayer = 0,
                                                   .layerCount = 1};

// An image drawn as a colour attachment copied whole into a host-visible buffer. Copies, not
// blits: a blit would convert (and re-encode) the codes.
void copyOut(const ::vk::raii::CommandBuffer& cmd, const vk::Image& image, const vk::Buffer& buffer,
             ::vk::Extent2D extent) {
    vk::imageBarrier(cmd, *image.image, vk::ImageState::ColorAttachment,
                     vk::ImageState::TransferSrc);
    cmd.copyImageToBuffer(*image.image, ::vk::ImageLayout::eTransferSrcOptimal, *buffer.buffer,
                          ::vk::BufferImageCopy{.imageSubresource = kColorLayer,
                                                .imageExtent = {extent.width, extent.height, 1}});
}

// The frame's results where they go: into the caller's image (compute's codes copied into its
// columns, or the image drawn left in `after`), or headless to the host (compute's codes are
// there already, the display image is copied); the radiance to the host when kept.
void recordDeliver(const ::vk::raii::CommandBuffer& cmd, const FrameTargets& t, const FrameEnd& end,
                   const ::vk::Rect2D& area) {
    const ::vk::Extent2D extent = t.spec.extent;
    if (const CallerFrame* caller = std::get_if<CallerFrame>(&end)) {
        const ColorTarget& target = caller->target;
        if (t.gamma) {
            vk::memoryBarrier(cmd, vk::MemoryState::ComputeWrite, vk::MemoryState::TransferRead);
            vk::imageBarrier(cmd, target.image, target.before, vk::ImageState::TransferDst);
            const ::vk::BufferImageCopy columns{
                .bufferOffset = ::vk::DeviceSize(area.offset.x) * 4,
                .bufferRowLength = extent.width,
                .imageSubresource = kColorLayer,
                .imageOffset = {area.offset.x, 0, 0},
                .imageExtent = {area.extent.width, extent.height, 1}};
            cmd.copyBufferToImage(*t.codes->buffer, target.image,
                                  ::vk::ImageLayout::eTransferDstOptimal, columns);
            vk::imageBarrier(cmd, target.image, vk::ImageState::TransferDst, caller->after);
        } else {
            vk::imageBarrier(cmd, target.image, vk::ImageState::ColorAttachment, caller->after);
        }
    } else if (t.gamma) {
        vk::memoryBarrier(cmd, vk::MemoryState::ComputeWrite, vk::MemoryState::HostRead);
    } else if (t.displayReadback) {
        copyOut(cmd, *t.display, *t.displayReadback, extent);
    }
    if (t.linearReadback) copyOut(cmd, *t.linear, *t.linearReadback, extent);
}

} // namespace

StampClock stampClock(const vk::Context& context) {
    const std::uint32_t validBits =
        context.physicalDevice.getQueueFamilyProperties()[context.queueFamily].timestampValidBits;
    return {.mask = validBits >= 64 ? ~std::uint64_t(0) : (std::uint64_t(1) << validBits) - 1,
            .msPerTick = context.properties.limits.timestampPeriod * 1e-6}; // ns → ms
}

void recordFrame(const ::vk::raii::CommandBuffer& cmd, const FrameTargets& t,
                 const ForwardPass& pass, const FrameInputs& inputs, int slot, const FrameEnd& end,
                 const FrameStamps& stamps) {
    assert(end.index() == t.spec.destination.index());
    auto stamp = [&](::vk::PipelineStageFlagBits2 stage, Stamp point) {
        if (stamps.pool) cmd.writeTimestamp2(stage, **stamps.pool, stamps.first + point);
    };
    if (stamps.pool) cmd.resetQueryPool(**stamps.pool, stamps.first, kStampCount);
    stamp(::vk::PipelineStageFlagBits2::eTopOfPipe, kStampStart);
    const ::vk::Rect2D area = drawnArea(end, t.spec.extent);
    recordForward(cmd, t, pass, inputs, slot, displayAttachment(t, end), area);
    stamp(::vk::PipelineStageFlagBits2::eColorAttachmentOutput, kStampScene);
    if (t.gamma) {
        recordEncode(cmd, t);
        stamp(::vk::PipelineStageFlagBits2::eComputeShader, kStampGamma);
    }
    recordDeliver(cmd, t, end, area);
    stamp(::vk::PipelineStageFlagBits2::eAllTransfer, kStampReadback);
    if (stamps.pool && stamps.copies) {
        // Only the stamps written: the gamma pass's is not without one.
        auto copy = [&](Stamp from, std::uint32_t count) {
            cmd.copyQueryPoolResults(
                **stamps.pool, stamps.first + from, count, *stamps.copies->buffer,
                (stamps.first + from) * sizeof(std::uint64_t), sizeof(std::uint64_t),
                ::vk::QueryResultFlagBits::e64 | ::vk::QueryResultFlagBits::eWait);
        };
        copy(kStampStart, t.gamma ? 3 : 2);
        copy(kStampReadback, 1);
    }
    vk::memoryBarrier(cmd, vk::MemoryState::TransferWrite, vk::MemoryState::HostRead);
}

} // namespace halfway::render
