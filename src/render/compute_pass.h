// The one way halfway sets up a compute pass: set layouts and the push-constant range from the
// module's slot (render/pipeline_interface.h), checked against the module's own reflection, one
// descriptor set per set of the slot written from the caller's resources, and the pipeline.
#pragma once

#include <cstddef>
#include <memory>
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

// A slot's compiled half: its set layouts, pipeline layout and pipeline. It holds nothing of a
// frame's, so it may be compiled on another thread and shared by passes (the scene resources
// keep the gamma pass's variants).
class ComputeProgram {
  public:
    // `module`: the slot's module, specialized in SPIR-V or through `specialization`. Throws
    // Error(BadInput) naming the module when its interface does not fit the slot. `cached`:
    // through the context's pipeline cache, which only the thread that records may use.
    ComputeProgram(const vk::Context& context, std::string_view slot, const shader::Words& module,
                   const ::vk::SpecializationInfo* specialization = nullptr, bool cached = true);

    const std::string& slot() const { return slot_; }
    std::uint32_t pushConstantSize() const { return pushSize_; }
    // The bindings of each set, as the layouts were made from them.
    const std::vector<std::vector<::vk::DescriptorSetLayoutBinding>>& bindings() const {
        return bindings_;
    }
    const std::vector<::vk::raii::DescriptorSetLayout>& setLayouts() const { return setLayouts_; }
    const ::vk::raii::PipelineLayout& layout() const { return layout_; }
    const ::vk::raii::Pipeline& pipeline() const { return pipeline_; }

  private:
    // Members in creation order; destruction runs bottom-up.
    std::string slot_;
    std::uint32_t pushSize_ = 0;
    std::vector<std::vector<::vk::DescriptorSetLayoutBinding>> bindings_;
    std::vector<::vk::raii::DescriptorSetLayout> setLayouts_;
    ::vk::raii::PipelineLayout layout_{nullptr};
    ::vk::raii::Pipeline pipeline_{nullptr};
};

// A program and the descriptor sets of one set of resources.
class ComputePass {
  public:
    // Compiles its own program (see ComputeProgram). Throws std::logic_error when `resources`
    // leave a binding of the slot without a descriptor.
    ComputePass(const vk::Context& context, std::string_view slot, const shader::Words& module,
                std::span<const ComputeResource> resources,
                const ::vk::SpecializationInfo* specialization = nullptr);
    // Over a program compiled elsewhere, which the pass keeps alive.
    ComputePass(const vk::Context& context, std::shared_ptr<const ComputeProgram> program,
                std::span<const ComputeResource> resources);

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

    std::uint32_t pushConstantSize() const { return program_->pushConstantSize(); }

  private:
    // Members in creation order; destruction runs bottom-up.
    std::shared_ptr<const ComputeProgram> program_;
    ::vk::raii::DescriptorPool pool_{nullptr};
    std::vector<::vk::raii::DescriptorSet> sets_;
};

} // namespace halfway::render
