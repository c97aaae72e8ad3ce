// Dear ImGui's draw data recorded into a frame's target after the frame's own passes, in a
// render pass of its own (loadOp LOAD), and a copy of the target as the frame left it.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <vector>

#include <imgui.h>

#include "image/image.h"
#include "vk/commands.h"
#include "vk/context.h"
#include "vk/resources.h"

namespace halfway::overlay {

// The image a frame drew into (a swapchain image, or any 4-byte colour format).
struct Target {
    ::vk::Image image;
    ::vk::Extent2D extent{};
    ::vk::Format format = ::vk::Format::eUndefined;
};

// Owns ImGui_ImplVulkan's state: its descriptor pool, the render pass it draws in (ImGui 1.86's
// Vulkan backend builds its pipeline for one render pass, so the pass and the backend follow
// the panel image's format) and an image of the targets' extent that the panel is drawn into,
// UNORM in the targets' channel order whatever their encoding. The panel is drawn only when its
// draw data changes; every frame copies the panel's windows from that image into the target (a
// software rasterizer spends far more on drawing ImGui's triangles each frame than on one copy).
// ImGui's window backgrounds must be opaque.
class Overlay {
  public:
    // Over the current ImGui context, which must outlive the overlay. `framesInFlight`: how
    // many frames may use ImGui's vertex buffers at once (it keeps one set per frame).
    Overlay(const vk::Context& context, int framesInFlight);
    ~Overlay();
    Overlay(const Overlay&) = delete;
    Overlay& operator=(const Overlay&) = delete;

    // Targets of `format` and `extent` from now on. Rebuilds the backend when the channel order
    // changes, the panel's image when it or the extent does; waits for the device only then.
    void prepare(::vk::Format format, ::vk::Extent2D extent);

    // Puts ImGui's current draw data (after ImGui::Render()) over `target`, which the frame left
    // in `before`, and leaves it in `after`: draws it into the panel's image when it changed,
    // then copies the panel's windows into the target. With `copyFirst`, the target as the
    // frame left it is copied out first (what copied() returns): the frame without the panel.
    void record(const ::vk::raii::CommandBuffer& cmd, const Target& target, vk::ImageState before,
                vk::ImageState after, bool copyFirst);

    // The last copyFirst frame's codes as RGBA; waits for the device.
    image::Image8 copied() const;

  private:
    void startBackend(::vk::Format format);
    void stopBackend();
    void buildImage();
    void drawPanel(const ::vk::raii::CommandBuffer& cmd, ImDrawData* draw);

    const vk::Context& context_;
    int framesInFlight_;
    ::vk::Format format_ = ::vk::Format::eUndefined;      // the targets'
    ::vk::Format panelFormat_ = ::vk::Format::eUndefined; // the panel image's
    ::vk::Extent2D extent_{};
    bool backend_ = false; // ImGui_ImplVulkan_Init done, Shutdown not yet
    // Members in creation order; destruction runs bottom-up.
    ::vk::raii::DescriptorPool pool_{nullptr};
    ::vk::raii::RenderPass renderPass_{nullptr};
    std::optional<vk::Image> image_; // the panel as last drawn, in TransferSrc between frames
    ::vk::raii::Framebuffer framebuffer_{nullptr};
    std::uint64_t drawn_ = 0;              // the draw data's hash when the image was drawn
    std::vector<::vk::ImageCopy> windows_; // ImGui's windows' rectangles in the image
    std::optional<vk::Buffer> copy_;
    Target copied_{};
};

} // namespace halfway::overlay
