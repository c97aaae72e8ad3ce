// The overlay: ImGui_ImplVulkan over halfway's device, its render pass and framebuffers.
#include "overlay/overlay.h"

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

bool isSrgb(::vk::Format format) {
    return format == ::vk::Format::eB8G8R8A8Srgb || format == ::vk::Format::eR8G8B8A8Srgb;
}

bool isBgra(::vk::Format format) {
    return format == ::vk::Format::eB8G8R8A8Unorm || format == ::vk::Format::eB8G8R8A8Srgb;
}

// The sRGB decoding of one colour channel (IEC 61966-2-1).
float linearFromSrgb(float code) {
    return code <= 0.04045f ? code / 12.92f : std::pow((code + 0.055f) / 1.055f, 2.4f);
}

} // namespace

Overlay::Overlay(const vk::Context& context, int framesInFlight)
    : context_(context), framesInFlight_(framesInFlight) {
    if (!ImGui::GetCurrentContext()) throw std::logic_error("overlay: no ImGui context");
    const ImGuiStyle& style = ImGui::GetStyle();
    for (int i = 0; i < ImGuiCol_COUNT; ++i)
        authoredColors_[std::size_t(i)] = style.Colors[i];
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
    // The frame's codes are kept (LOAD) and the panel drawn over them; the layout stays that of
    // a colour attachment, the barriers around the pass move the image in and out of it.
    const ::vk::AttachmentDescription attachment{
        .format = format,
        .samples = ::vk::SampleCountFlagBits::e1,
        .loadOp = ::vk::AttachmentLoadOp::eLoad,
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

    ImGuiStyle& style = ImGui::GetStyle();
    for (int i = 0; i < ImGuiCol_COUNT; ++i) {
        ImVec4 c = authoredColors_[std::size_t(i)];
        if (isSrgb(format))
            c = {linearFromSrgb(c.x), linearFromSrgb(c.y), linearFromSrgb(c.z), c.w};
        style.Colors[i] = c;
    }
}

void Overlay::stopBackend() {
    if (!backend_) return;
    ImGui_ImplVulkan_Shutdown();
    backend_ = false;
    framebuffers_.clear();
    renderPass_ = nullptr;
    pool_ = nullptr; // with it the font's descriptor set, which the backend does not free
}

void Overlay::prepare(::vk::Format format, ::vk::Extent2D extent, bool targetsNew) {
    const bool formatNew = format != format_;
    if (!formatNew && !targetsNew && extent == extent_) return;
    context_.device.waitIdle(); // frames in flight may still use the framebuffers
    framebuffers_.clear();
    if (formatNew) {
        stopBackend();
        startBackend(format);
    }
    format_ = format;
    extent_ = extent;
}

const ::vk::raii::Framebuffer& Overlay::framebuffer(const Target& target) {
    for (const auto& [view, framebuffer] : framebuffers_)
        if (view == target.view) return framebuffer;
    framebuffers_.emplace_back(target.view,
                               context_.device.createFramebuffer({.renderPass = *renderPass_,
                                                                  .attachmentCount = 1,
                                                                  .pAttachments = &target.view,
                                                                  .width = target.extent.width,
                                                                  .height = target.extent.height,
                                                                  .layers = 1}));
    return framebuffers_.back().second;
}

void Overlay::record(const ::vk::raii::CommandBuffer& cmd, const Target& target,
                     vk::ImageState before, vk::ImageState after, bool copyFirst) {
    if (!backend_ || target.format != format_ || target.extent != extent_)
        throw std::logic_error("overlay: record() for a target prepare() was not given");
    vk::ImageState state = before;
    if (copyFirst) {
        if (vk::bytesPerTexel(target.format) != 4)
            throw std::logic_error("overlay: the copy needs a 4-byte format");
        const ::vk::DeviceSize bytes =
            ::vk::DeviceSize(target.extent.width) * target.extent.height * 4;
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
    // would draw outside this one: the next frame's fits.
    ImDrawData* draw = ImGui::GetDrawData();
    const bool fits =
        draw &&
        draw->DisplaySize.x * draw->FramebufferScale.x <= float(target.extent.width) + 0.5f &&
        draw->DisplaySize.y * draw->FramebufferScale.y <= float(target.extent.height) + 0.5f;
    if (fits && draw->CmdListsCount > 0) {
        vk::imageBarrier(cmd, target.image, state, vk::ImageState::ColorAttachment);
        state = vk::ImageState::ColorAttachment;
        cmd.beginRenderPass({.renderPass = *renderPass_,
                             .framebuffer = *framebuffer(target),
                             .renderArea = {.extent = target.extent}},
                            ::vk::SubpassContents::eInline);
        ImGui_ImplVulkan_RenderDrawData(draw, *cmd);
        cmd.endRenderPass();
    }
    if (state != after) vk::imageBarrier(cmd, target.image, state, after);
}

image::Image8 Overlay::copied() const {
    if (!copy_) throw std::logic_error("overlay: no frame was copied");
    context_.device.waitIdle();
    const int w = int(copied_.extent.width), h = int(copied_.extent.height);
    image::Image8 codes{w, h, std::vector<std::uint8_t>(std::size_t(w) * h * 4)};
    const auto* bytes = static_cast<const std::uint8_t*>(copy_->mapped);
    const bool bgra = isBgra(copied_.format);
    for (std::size_t p = 0; p < std::size_t(w) * h; ++p)
        for (int c = 0; c < 4; ++c)
            codes.rgba[p * 4 + c] = bytes[p * 4 + (bgra && c < 3 ? 2 - c : c)];
    return codes;
}

} // namespace halfway::overlay
