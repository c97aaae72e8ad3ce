// The descriptor writer every pass fills its sets with: collect the writes, then update a set.
#pragma once

#include <cstdint>
#include <deque>
#include <vector>

#include <vulkan/vulkan_raii.hpp>

namespace halfway::vk {

class DescriptorWriter {
  public:
    // A uniform or storage buffer, plain or dynamic; `range` bytes from `offset` (for a dynamic
    // one, the block each draw's offset selects).
    DescriptorWriter& writeBuffer(std::uint32_t binding, ::vk::DescriptorType type,
                                  ::vk::Buffer buffer, ::vk::DeviceSize range = VK_WHOLE_SIZE,
                                  ::vk::DeviceSize offset = 0);
    // A combined image sampler, read in `layout`.
    DescriptorWriter&
    writeImage(std::uint32_t binding, ::vk::DescriptorType type, ::vk::Sampler sampler,
               ::vk::ImageView view,
               ::vk::ImageLayout layout = ::vk::ImageLayout::eShaderReadOnlyOptimal);
    // A uniform or storage texel buffer.
    DescriptorWriter& writeTexelBuffer(std::uint32_t binding, ::vk::DescriptorType type,
                                       ::vk::BufferView view);

    // Writes every descriptor collected so far into `set`; the writer keeps them, so the same
    // writes can go to another set.
    void update(const ::vk::raii::Device& device, ::vk::DescriptorSet set);
    void clear();

  private:
    // Deques: the writes point into them, and adding an element must not move the others.
    std::deque<::vk::DescriptorBufferInfo> buffers_;
    std::deque<::vk::DescriptorImageInfo> images_;
    std::deque<::vk::BufferView> texelBuffers_;
    std::vector<::vk::WriteDescriptorSet> writes_;
};

} // namespace halfway::vk
