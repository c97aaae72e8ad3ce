// The one description of what halfway's pipelines expect of each SPIR-V module: the renderer
// builds its descriptor set layouts from it and `halfway validate` compares modules with it.
#pragma once

#include <cstdint>
#include <initializer_list>
#include <string>
#include <string_view>
#include <vector>

#include <vulkan/vulkan_raii.hpp>

#include "shader/reflect.h"

namespace halfway::render {

// The values halfway's passes can give one specialization constant.
struct SpecChoice {
    std::uint32_t id = 0;
    std::string name; // for reports: "light count"
    std::vector<std::uint32_t> values;
};

// One module of halfway, named as its file is without ".spv" ("forward.frag").
struct ModuleSlot {
    std::string name;
    shader::Interface expected;      // entry point "main" of the slot's stage, lists sorted
    std::vector<SpecChoice> choices; // every constant of expected.specConstants, in id order
};

// The constant_id of forward.frag's constant `name` (shading.h's HW_FORWARD_CONSTANTS).
std::uint32_t forwardConstantId(std::string_view name);

// Every module slot; adding a module to halfway is adding one entry here.
const std::vector<ModuleSlot>& moduleSlots();

// The slot named `name`, or nullptr.
const ModuleSlot* findSlot(std::string_view name);

// The layout bindings of descriptor set `set` for a pipeline made of the named slots: each
// binding one descriptor, visible to the stages of the slots that declare it.
std::vector<::vk::DescriptorSetLayoutBinding>
layoutBindings(std::initializer_list<std::string_view> slots, std::uint32_t set);

// The number of descriptor sets a pipeline made of the named slots uses.
std::uint32_t setCount(std::initializer_list<std::string_view> slots);

::vk::DescriptorType toVulkan(shader::DescriptorType type);
::vk::ShaderStageFlagBits toVulkan(shader::Stage stage);

// How `actual` (reflected from a module) differs from the slot's description, one message per
// difference; empty when they match. With `subset`, bindings, inputs and outputs may be absent
// from `actual` (a specialized variant whose dead code, and so its descriptors, was removed)
// but what is there must match.
std::vector<std::string> compareInterface(const ModuleSlot& slot, const shader::Interface& actual,
                                          bool subset = false);

} // namespace halfway::render
