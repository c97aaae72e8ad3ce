// The descriptor writer.
#include "vk/descriptors.h"

namespace halfway::vk {

DescriptorWriter& DescriptorWriter::writeBuffer(std::uint32_t binding, ::vk::DescriptorType type,
                                                ::vk::Buffer buffer, ::vk::DeviceSize range,
                                                ::vk::DeviceSize offset) {
    const auto& info = buffers_.emplace_back(
        ::vk::DescriptorBufferInfo{.buffer = buffer, .offset = offset, .range = range});
    writes_.push_back({.dstBinding = binding,
                       .descriptorCount = 1,
                       .descriptorType = type,
                       .pBufferInfo = &info});
    return *this;
}

DescriptorWriter& DescriptorWriter::writeImage(std::uint32_t binding, ::vk::DescriptorType type,
                                               ::vk::Sampler sampler, ::vk::ImageView view,
                                               ::vk::ImageLayout layout) {
    const auto& info = images_.emplace_back(
        ::vk::DescriptorImageInfo{.sampler = sampler, .imageView = view, .imageLayout = layout});
    writes_.push_back(
        {.dstBinding = binding, .descriptorCount = 1, .descriptorType = type, .pImageInfo = &info});
    return *this;
}

DescriptorWriter& DescriptorWriter::writeTexelBuffer(std::uint32_t binding,
                                                     ::vk::DescriptorType type,
                                                     ::vk::BufferView view) {
    const auto& info = texelBuffers_.emplace_back(view);
    writes_.push_back({.dstBinding = binding,
                       .descriptorCount = 1,
                       .descriptorType = type,
                       .pTexelBufferView = &info});
    return *this;
}

void DescriptorWriter::update(const ::vk::raii::Device& device, ::vk::DescriptorSet set) {
    for (auto& write : writes_)
        write.dstSet = set;
    device.updateDescriptorSets(writes_, {});
}

void DescriptorWriter::clear() {
    buffers_.clear();
    images_.clear();
    texelBuffers_.clear();
    writes_.clear();
}

} // namespace halfway::vk
