// The overlay: ImGui_ImplVulkan over halfway's device, its render pass and framebuffers.
#include "overlay/overlay.h"

#include <algorithm>
#include <cfloat>
#include <cmath>
#include <string>

#include <backends/imgui_impl_vulkan.h>

#include "base/error.h"

namespace halfway::overlay {
namespace {

// ImGui's backend reports its own Vulkan failures through this hook only.
void checkResult(VkResult result) {
    if (result < 0) throwIo("ImGui's Vulkan backend: " + ::vk::to_string(::vk::Result(result)));
}

// The panel's image stores ImGui's colours as the codes they are, in the target's channel
// order: its windows are copied into an sRGB or a UNORM target bit for bit, so a target that
// changes encoding (the G key) keeps the backend, its pipeline and the image.
::vk::Format panelFormat(::vk::Format target) {
    return vk::isBgra(target) ? ::vk::Format::eB8G8R8A8Unorm : ::vk::Format::eR8G8B8A8Unorm;
}

} // namespace

Overlay::Overlay(const vk::Context& context, int framesInFlight)
    : context_(context), framesInFlight_(framesInFlight) {
    if (!ImGui::GetCurrentContext()) throw std::logic_error("overlay: no ImGui context");
}

Overlay::~Overlay() {
    stopBackend(); // the caller waited for the device: nothing of ImGui's is in use
}

void Overlay::startBackend(::vk::Format format) {
    // One combined image sampler: the font atlas's, the only texture the panel draws.
    const ::vk::DescriptorPoolSize size{.type = ::vk::DescriptorType::eCombinedImageSampler,
                                        .descriptorCount = 1};
    pool_ = context_.device.createDescriptorPool(
        {.maxSets = 1, .poolSizeCount = 1, .pPoolSizes = &size});
    // The panel's image starts clear each time the panel is drawn into it; the barriers around
    // the pass move it in and out of the colour attachment layout.
    const ::vk::AttachmentDescription attachment{
        .format = format,
        .samples = ::vk::SampleCountFlagBits::e1,
        .loadOp = ::vk::AttachmentLoadOp::eClear,
        .storeOp = ::vk::AttachmentStoreOp::eStore,
        .stencilLoadOp = ::vk::AttachmentLoadOp::eDontCare,
        .stencilStoreOp = ::vk::AttachmentStoreOp::eDontCare,
        .initialLayout = ::vk::ImageLayout::eColorAttachmentOptimal,
        .finalLayout = ::vk::ImageLayout::eColorAttachmentOptimal};
    const ::vk::AttachmentReference color{.attachment = 0,
                                          .layout = ::vk::ImageLayout::eColorAttachmentOptimal};
    const ::vk::SubpassDescription subpass{.pipelineBindPoint = ::vk::PipelineBindPoint::eGraphics,
                                           .colorAttachmentCount = 1,
                                           .pColorAttachments = &color};
    renderPass_ = context_.device.createRenderPass({.attachmentCount = 1,
                                                    .pAttachments = &attachment,
                                                    .subpassCount = 1,
                                                    .pSubpasses = &subpass});

    ImGui_ImplVulkan_InitInfo info{};
    info.Instance = *context_.instance;
    info.PhysicalDevice = *context_.physicalDevice;
    info.Device = *context_.device;
    info.QueueFamily = context_.queueFamily;
    info.Queue = *context_.queue;
    info.PipelineCache = *context_.pipelineCache;
    info.DescriptorPool = *pool_;
    info.Subpass = 0;
    info.MinImageCount = std::uint32_t(std::max(framesInFlight_, 2)); // the backend's minimum
    info.ImageCount = info.MinImageCount;
    info.MSAASamples = VK_SAMPLE_COUNT_1_BIT;
    info.CheckVkResultFn = checkResult;
    if (!ImGui_ImplVulkan_Init(&info, *renderPass_)) throwIo("ImGui's Vulkan backend: init failed");
    backend_ = true;
    vk::submitAndWait(context_, [](const ::vk::raii::CommandBuffer& cmd) {
        if (!ImGui_ImplVulkan_CreateFontsTexture(*cmd))
            throwIo("ImGui's Vulkan backend: the font atlas did not upload");
    });
    ImGui_ImplVulkan_DestroyFontUploadObjects();
}

void Overlay::stopBackend() {
    if (!backend_) return;
    ImGui_ImplVulkan_Shutdown();
    backend_ = false;
    framebuffer_ = nullptr;
    image_.reset();
    renderPass_ = nullptr;
    pool_ = nullptr; // with it the font's descriptor set, which the backend does not free
}

void Overlay::prepare(::vk::Format format, ::vk::Extent2D extent) {
    format_ = format;
    const ::vk::Format panel = panelFormat(format);
    if (panel == panelFormat_ && extent == extent_) return;
    context_.device.waitIdle(); // frames in flight may still copy from the panel's image
    if (panel != panelFormat_) {
        stopBackend();
        startBackend(panel);
    }
    panelFormat_ = panel;
    extent_ = extent;
    buildImage();
}

void Overlay::buildImage() {
    framebuffer_ = nullptr;
    image_.reset();
    using Usage = ::vk::ImageUsageFlagBits;
    image_ = vk::createImage(context_, {.format = panelFormat_,
                                        .extent = extent_,
                                        .usage = Usage::eColorAttachment | Usage::eTransferSrc});
    const ::vk::ImageView view = *image_->view;
    framebuffer_ = context_.device.createFramebuffer({.renderPass = *renderPass_,
                                                      .attachmentCount = 1,
                                                      .pAttachments = &view,
                                                      .width = extent_.width,
                                                      .height = extent_.height,
                                                      .layers = 1});
    vk::submitAndWait(context_, [&](const ::vk::raii::CommandBuffer& cmd) {
        vk::imageBarrier(cmd, *image_->image, vk::ImageState::Undefined,
                         vk::ImageState::TransferSrc);
    });
    drawn_ = 0;
    windows_.clear();
}

namespace {

// FNV-1a over the draw data: equal hashes, the same panel (to the hash's odds).
std::uint64_t hashOf(const ImDrawData& draw) {
    std::uint64_t h = 14695981039346656037ull;
    auto add = [&h](const void* data, std::size_t bytes) {
        const auto* p = static_cast<const unsigned char*>(data);
        for (std::size_t i = 0; i < bytes; ++i)
            h = (h ^ p[i]) * 1099511628211ull;
    };
    add(&draw.DisplaySize, sizeof draw.DisplaySize);
    for (int l = 0; l < draw.CmdListsCount; ++l) {
        const ImDrawList& list = *draw.CmdLists[l];
        add(list.VtxBuffer.Data, std::size_t(list.VtxBuffer.Size) * sizeof(ImDrawVert));
        add(list.IdxBuffer.Data, std::size_t(list.IdxBuffer.Size) * sizeof(ImDrawIdx));
        for (const ImDrawCmd& c : list.CmdBuffer) {
            add(&c.ClipRect, sizeof c.ClipRect);
            add(&c.ElemCount, sizeof c.ElemCount);
        }
    }
    return h;
}

} // namespace

void Overlay::drawPanel(const ::vk::raii::CommandBuffer& cmd, ImDrawData* draw) {
    vk::imageBarrier(cmd, *image_->image, vk::ImageState::TransferSrc,
                     vk::ImageState::ColorAttachment);
    const ::vk::ClearValue clear{.color = {.float32 = std::array<float, 4>{0, 0, 0, 0}}};
    cmd.beginRenderPass({.renderPass = *renderPass_,
                         .framebuffer = *framebuffer_,
                         .renderArea = {.extent = extent_},
                         .clearValueCount = 1,
                         .pClearValues = &clear},
                        ::vk::SubpassContents::eInline);
    ImGui_ImplVulkan_RenderDrawData(draw, *cmd);
    cmd.endRenderPass();
    vk::imageBarrier(cmd, *image_->image, vk::ImageState::ColorAttachment,
                     vk::ImageState::TransferSrc);
    // Each ImGui window (a draw list) covers the bounding box of its vertices.
    windows_.clear();
    const ImVec2 origin = draw->DisplayPos, scale = draw->FramebufferScale;
    const ::vk::ImageSubresourceLayers color{.aspectMask = ::vk::ImageAspectFlagBits::eColor,
                                             .layerCount = 1};
    for (int l = 0; l < draw->CmdListsCount; ++l) {
        float x0 = FLT_MAX, y0 = FLT_MAX, x1 = -FLT_MAX, y1 = -FLT_MAX;
        for (const ImDrawVert& v : draw->CmdLists[l]->VtxBuffer) {
            x0 = std::min(x0, v.pos.x);
            y0 = std::min(y0, v.pos.y);
            x1 = std::max(x1, v.pos.x);
            y1 = std::max(y1, v.pos.y);
        }
        const int left =
            std::clamp(int(std::floor((x0 - origin.x) * scale.x)), 0, int(extent_.width));
        const int top =
            std::clamp(int(std::floor((y0 - origin.y) * scale.y)), 0, int(extent_.height));
        const int right =
            std::clamp(int(std::ceil((x1 - origin.x) * scale.x)), 0, int(extent_.width));
        const int bottom =
            std::clamp(int(std::ceil((y1 - origin.y) * scale.y)), 0, int(extent_.height));
        if (right <= left || bottom <= top) continue;
        const ::vk::Offset3D at{left, top, 0};
        windows_.push_back(
            {.srcSubresource = color,
             .srcOffset = at,
             .dstSubresource = color,
             .dstOffset = at,
             .extent = {std::uint32_t(right - left), std::uint32_t(bottom - top), 1}});
    }
    // A copy's destination regions must not overlap: a window inside another (a combo's list
    // over the panel) goes, two that overlap otherwise become their bounding box.
    auto inside = [](const ::vk::ImageCopy& a, const ::vk::ImageCopy& b) {
        return a.dstOffset.x >= b.dstOffset.x && a.dstOffset.y >= b.dstOffset.y &&
               a.dstOffset.x + a.extent.width <= b.dstOffset.x + b.extent.width &&
               a.dstOffset.y + a.extent.height <= b.dstOffset.y + b.extent.height;
    };
    auto overlap = [](const ::vk::ImageCopy& a, const ::vk::ImageCopy& b) {
        return a.dstOffset.x < b.dstOffset.x + int(b.extent.width) &&
               b.dstOffset.x < a.dstOffset.x + int(a.extent.width) &&
               a.dstOffset.y < b.dstOffset.y + int(b.extent.height) &&
               b.dstOffset.y < a.dstOffset.y + int(a.extent.height);
    };
    for (bool merged = true; merged;) {
        merged = false;
        for (std::size_t i = 0; i < windows_.size() && !merged; ++i)
            for (std::size_t j = 0; j < windows_.size() && !merged; ++j) {
                if (i == j || !overlap(windows_[i], windows_[j])) continue;
                ::vk::ImageCopy& a = windows_[i];
                const ::vk::ImageCopy b = windows_[j];
                if (!inside(b, a)) {
                    const int x0 = std::min(a.dstOffset.x, b.dstOffset.x);
                    const int y0 = std::min(a.dstOffset.y, b.dstOffset.y);
                    const int x1 = std::max(a.dstOffset.x + int(a.extent.width),
                                            b.dstOffset.x + int(b.extent.width));
                    const int y1 = std::max(a.dstOffset.y + int(a.extent.height),
                                            b.dstOffset.y + int(b.extent.height));
                    a.srcOffset = a.dstOffset = ::vk::Offset3D{x0, y0, 0};
                    a.extent = ::vk::Extent3D{std::uint32_t(x1 - x0), std::uint32_t(y1 - y0), 1};
                }
                windows_.erase(windows_.begin() + std::ptrdiff_t(j));
                merged = true;
            }
    }
}

void Overlay::record(const ::vk::raii::CommandBuffer& cmd, const Target& target,
                     vk::ImageState before, vk::ImageState after, bool copyFirst) {
    if (!backend_ || target.format != format_ || target.extent != extent_)
        throw std::logic_error("overlay: record() for a target prepare() was not given");
    vk::ImageState state = before;
    if (copyFirst) {
        const ::vk::DeviceSize bytes =
            ::vk::DeviceSize(target.extent.width) * target.extent.height * 4;
        if (vk::bytesPerTexel(target.format) != 4)
            throw std::logic_error("overlay: the copy needs a 4-byte format");
        if (!copy_ || copy_->size != bytes) {
            context_.device.waitIdle(); // an earlier frame may still copy into the old one
            copy_.reset();
            copy_ = vk::createBuffer(context_, bytes, ::vk::BufferUsageFlagBits::eTransferDst,
                                     vk::MemoryUse::Readback);
        }
        vk::imageBarrier(cmd, target.image, state, vk::ImageState::TransferSrc);
        state = vk::ImageState::TransferSrc;
        cmd.copyImageToBuffer(
            target.image, ::vk::ImageLayout::eTransferSrcOptimal, *copy_->buffer,
            ::vk::BufferImageCopy{
                .imageSubresource = {.aspectMask = ::vk::ImageAspectFlagBits::eColor,
                                     .layerCount = 1},
                .imageExtent = {target.extent.width, target.extent.height, 1}});
        vk::memoryBarrier(cmd, vk::MemoryState::TransferWrite, vk::MemoryState::HostRead);
        copied_ = target;
    }
    // Draw data laid out for a larger target (built before a resize reached the swapchain)
    // would not fit in this one: the panel as last drawn stays, and the next frame's fits.
    ImDrawData* draw = ImGui::GetDrawData();
    const bool fits =
        draw &&
        draw->DisplaySize.x * draw->FramebufferScale.x <= float(target.extent.width) + 0.5f &&
        draw->DisplaySize.y * draw->FramebufferScale.y <= float(target.extent.height) + 0.5f;
    if (fits) {
        const std::uint64_t hash = hashOf(*draw);
        if (hash != drawn_) {
            drawPanel(cmd, draw);
            drawn_ = hash;
        }
    }
    if (!windows_.empty()) {
        vk::imageBarrier(cmd, target.image, state, vk::ImageState::TransferDst);
        state = vk::ImageState::TransferDst;
        cmd.copyImage(*image_->image, ::vk::ImageLayout::eTransferSrcOptimal, target.image,
                      ::vk::ImageLayout::eTransferDstOptimal, windows_);
    }
    if (state != after) vk::imageBarrier(cmd, target.image, state, after);
}

image::Image8 Overlay::copied() const {
    if (!copy_) throw std::logic_error("overlay: no frame was copied");
    context_.device.waitIdle();
    const int w = int(copied_.extent.width), h = int(copied_.extent.height);
    image::Image8 codes{w, h, std::vector<std::uint8_t>(std::size_t(w) * h * 4)};
    const auto* bytes = static_cast<const std::uint8_t*>(copy_->mapped);
    const bool bgra = vk::isBgra(copied_.format);
    for (std::size_t p = 0; p < std::size_t(w) * h; ++p)
        for (int c = 0; c < 4; ++c)
            codes.rgba[p * 4 + c] = bytes[p * 4 + (bgra && c < 3 ? 2 - c : c)];
    return codes;
}

} // namespace halfway::overlay
