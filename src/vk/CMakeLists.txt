# vk: instance, device, resources, commands and barriers over Vulkan-Hpp RAII. Knows no scenes.
add_library(halfway_vk STATIC context.cpp resources.cpp commands.cpp shader_module.cpp)
target_link_libraries(halfway_vk PUBLIC halfway_base halfway_shader Vulkan::Vulkan)
target_compile_definitions(halfway_vk PUBLIC VULKAN_HPP_NO_CONSTRUCTORS VULKAN_HPP_NO_SPACESHIP_OPERATOR
  HALFWAY_SPIRV_DIR="${HALFWAY_SPIRV_DIR}")
target_precompile_headers(halfway_vk PUBLIC <vulkan/vulkan_raii.hpp>)
