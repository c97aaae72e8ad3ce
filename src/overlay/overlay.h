// Dear ImGui's draw data recorded into a frame's target after the frame's own passes, in a
// render pass of its own (loadOp LOAD), and a copy of the target as the frame left it.
#pragma once

#include <array>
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
    ::vk::ImageView view;
    ::vk::Extent2D extent{};
    ::vk::Format format = ::vk::Format::eUndefined;
};

// Owns ImGui_ImplVulkan's state: its descriptor pool, the render pass it draws in and a
// framebuffer per target view. ImGui 1.86's Vulkan backend builds its pipeline for one render
// pass, so the render pass (and with it the backend) follows the targets' format.
class Overlay {
  public:
    // Over the current ImGui context, which must outlive the overlay. `framesInFlight`: how
    // many frames may use ImGui's vertex buffers at once (it keeps one set per frame).
    Overlay(const vk::Context& context, int framesInFlight);
    ~Overlay();
    Overlay(const Overlay&) = delete;
    Overlay& operator=(const Overlay&) = delete;

    // Targets of `format` and `extent` from now on; `targetsNew`: their images and views were
    // recreated (a new swapchain of the same format and extent keeps nothing either). Rebuilds
    // the backend when the format changes, the framebuffers when anything does; waits for the
    // device only then.
    void prepare(::vk::Format format, ::vk::Extent2D extent, bool targetsNew);

    // Records ImGui's current draw data (after ImGui::Render()) over `target`, which the frame
    // left in `before`, and leaves it in `after`. With `copyFirst`, the target as the frame left
    // it is copied first (what copied() returns): a screenshot of the frame without the panel.
    void record(const ::vk::raii::CommandBuffer& cmd, const Target& target, vk::ImageState before,
                vk::ImageState after, bool copyFirst);

    // The last copyFirst frame's codes as RGBA; waits for the device.
    image::Image8 copied() const;

  private:
    void startBackend(::vk::Format format);
    void stopBackend();
    const ::vk::raii::Framebuffer& framebuffer(const Target& target);

    const vk::Context& context_;
    int framesInFlight_;
    ::vk::Format format_ = ::vk::Format::eUndefined;
    ::vk::Extent2D extent_{};
    bool backend_ = false; // ImGui_ImplVulkan_Init done, Shutdown not yet
    // ImGui's colours are sRGB codes; an sRGB target would encode them again, so it is handed
    // their linear values instead (the style's colours as the overlay found them are kept here).
    std::array<ImVec4, ImGuiCol_COUNT> authoredColors_{};
    // Members in creation order; destruction runs bottom-up.
    ::vk::raii::DescriptorPool pool_{nullptr};
    ::vk::raii::RenderPass renderPass_{nullptr};
    std::vector<std::pair<::vk::ImageView, ::vk::raii::Framebuffer>> framebuffers_;
    std::optional<vk::Buffer> copy_;
    Target copied_{};
};

} // namespace halfway::overlay
