// The one way halfway sets up a compute pass: set layouts and the push-constant range from the
// module's slot (render/pipeline_interface.h), checked against the module's own reflection, one
// descriptor set per set of the slot written from the caller's resources, and the pipeline.
#pragma once

#include <cstddef>
#include <span>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

#include "shader/spirv.h"
#include "vk/context.h"

namespace halfway::render {

// What one binding of the slot's layout reads or writes; the descriptor type is the slot's.
struct ComputeResource {
    std::uint32_t set = 0, binding = 0;
    ::vk::DescriptorImageInfo image{};   // a combined image sampler
    ::vk::DescriptorBufferInfo buffer{}; // a uniform or storage buffer
    ::vk::BufferView texelBuffer{};      // a uniform texel buffer
};

class ComputePass {
  public:
    // `module`: the slot's module, specialized in SPIR-V or through `specialization`. Throws
    // Error(BadInput) naming the module when its interface does not fit the slot, and
    // std::logic_error when `resources` leave a binding of the slot without a descriptor.
    ComputePass(const vk::Context& context, std::string_view slot, const shader::Words& module,
                std::span<const ComputeResource> resources,
                const ::vk::SpecializationInfo* specialization = nullptr);

    // Binds the pipeline and the sets, pushes `push` (exactly the slot's push-constant size)
    // and dispatches the groups.
    void dispatch(const ::vk::raii::CommandBuffer& cmd, std::uint32_t groupsX,
                  std::uint32_t groupsY, std::uint32_t groupsZ,
                  std::span<const std::byte> push = {}) const;
    template <typename Push>
    requires std::is_trivially_copyable_v<Push>
    void dispatch(const ::vk::raii::CommandBuffer& cmd, std::uint32_t groupsX,
                  std::uint32_t groupsY, std::uint32_t groupsZ, const Push& push) const {
        dispatch(cmd, groupsX, groupsY, groupsZ, std::as_bytes(std::span(&push, 1)));
    }

    std::uint32_t pushConstantSize() const { return pushSize_; }

  private:
    // Members in creation order; destruction runs bottom-up.
    std::string slot_;
    std::uint32_t pushSize_ = 0;
    std::vector<::vk::raii::DescriptorSetLayout> setLayouts_;
    ::vk::raii::PipelineLayout layout_{nullptr};
    ::vk::raii::DescriptorPool pool_{nullptr};
    std::vector<::vk::raii::DescriptorSet> sets_;
    ::vk::raii::Pipeline pipeline_{nullptr};
};

} // namespace halfway::render
