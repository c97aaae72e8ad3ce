// The gamma post-process compute pass: reads the linear intermediate image, writes packed
// RGBA8 display codes into a host-visible buffer (no readback copy needed).
#pragma once

#include <string>

#include "render/compute_pass.h"
#include "shader/spirv.h"
#include "vk/resources.h"

namespace halfway::render {

// gamma.comp's specialization data, one member per constant_id (HW_SPEC_GAMMA_*).
struct GammaVariant {
    std::int32_t transfer = 0;
    std::uint32_t groupX = 64; // ×4 pixels an invocation: 3–4% faster than 16×16 on lavapipe, 256×4 slower
    std::uint32_t groupY = 4;
    VkBool32 bgra = VK_FALSE; // codes in B, G, R, A byte order, for a B8G8R8A8 swapchain copy
};

class GammaPass {
  public:
    GammaPass(const vk::Context& context, const vk::Image& linear, const vk::Buffer& codes,
              const GammaVariant& variant, float gammaValue,
              const shader::Words* module = nullptr); // null: vk::loadModule("gamma.comp")
    // Dispatches over the image; the caller puts `linear` in ComputeSampled first.
    void record(const ::vk::raii::CommandBuffer& cmd) const;
    std::string describe() const;

  private:
    // Members in creation order; destruction runs bottom-up.
    ::vk::raii::Sampler sampler_;
    ComputePass pass_;
    GammaVariant variant_;
    ::vk::Extent2D extent_;
    float gammaValue_;
};

} // namespace halfway::render
