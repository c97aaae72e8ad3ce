// The gamma post-process compute pass: reads the linear intermediate image, writes packed
// RGBA8 display codes into a host-visible buffer (no readback copy needed).
#pragma once

#include <compare>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "render/compute_pass.h"
#include "shader/spirv.h"
#include "vk/resources.h"

namespace halfway::render {

// gamma.comp's specialization data, one member per constant_id (HW_SPEC_GAMMA_*).
struct GammaVariant {
    std::int32_t transfer = 0;
    // Set by GammaPass from the image: one row per group (docs/performance.md), and how its
    // format is read (HW_GAMMA_READ_*).
    std::uint32_t groupX = 0;
    std::uint32_t groupY = 1;
    VkBool32 bgra = VK_FALSE; // codes in B, G, R, A byte order, for a B8G8R8A8 swapchain copy
    std::int32_t read = 0;
    auto operator<=>(const GammaVariant&) const = default;
};

// gamma.comp compiled for one variant: what a pass over an intermediate of that format and
// width runs. It holds nothing of a frame's, so it may be compiled ahead, on another thread.
struct GammaProgram {
    GammaVariant variant;
    std::shared_ptr<const ComputeProgram> program;
};

// The variant a pass over an intermediate of `format`, `width` pixels wide runs: `caller`'s
// transfer and byte order, with the read of the format and the workgroup the width decides.
GammaVariant gammaVariantFor(const vk::Context& context, GammaVariant caller,
                             ::vk::Format intermediate, std::uint32_t width);
// What a variant reads and writes, for --verbose: "transfer=0, workgroup 320x1, ...".
std::string describeGamma(const GammaVariant& variant);
// `module` (gamma.comp) compiled for `variant`, a gammaVariantFor() result; `cached` as
// ComputeProgram's.
GammaProgram compileGamma(const vk::Context& context, const GammaVariant& variant,
                          const shader::Words& module, bool cached = true);

// The display code of every table entry of an intermediate format (shading.h, HW_GAMMA_READ_*):
// every non-negative half up to 1.0 for R16G16B16A16_SFLOAT, every byte for R8G8B8A8_UNORM, none
// for R32G32B32A32_SFLOAT (the shader evaluates the curve). shading.h's encode in double, rounded
// as the CPU reference rounds, so that the pass and the reference cannot drift.
std::vector<std::uint8_t> gammaCodeTable(::vk::Format intermediate, std::int32_t transfer,
                                         double gammaValue);

class GammaPass {
  public:
    // `linear` must be created with eMutableFormat: the pass reads its bits through an
    // integer view.
    // `program`: compiled for gammaVariantFor(variant, linear's format and width) (else
    // std::logic_error); null compiles one here from vk::loadModule("gamma.comp").
    GammaPass(const vk::Context& context, const vk::Image& linear, const vk::Buffer& codes,
              const GammaVariant& variant, double gammaValue,
              const GammaProgram* program = nullptr);
    // Dispatches over the image; the caller puts `linear` in ComputeSampled first.
    void record(const ::vk::raii::CommandBuffer& cmd) const;
    std::string describe() const;

  private:
    // Members in creation order; destruction runs bottom-up.
    ::vk::raii::Sampler sampler_;
    ::vk::raii::ImageView bitsView_;
    vk::Buffer table_;
    ::vk::raii::BufferView tableView_;
    GammaVariant variant_;
    ComputePass pass_;
    ::vk::Extent2D extent_;
    float gammaValue_;
};

} // namespace halfway::render
