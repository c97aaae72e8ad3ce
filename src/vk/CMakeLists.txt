# vk: instance, device, resources, descriptor writes, commands and barriers over Vulkan-Hpp RAII.
# Knows no scenes.
add_library(halfway_vk STATIC context.cpp resources.cpp commands.cpp shader_module.cpp
  descriptors.cpp)
# halfway's SPIR-V is built in (halfway_builtin_spirv, shaders/CMakeLists.txt): no build-tree path.
target_link_libraries(halfway_vk PUBLIC halfway_base halfway_shader Vulkan::Vulkan
                      PRIVATE halfway_builtin_spirv)
target_compile_definitions(halfway_vk PUBLIC VULKAN_HPP_NO_CONSTRUCTORS VULKAN_HPP_NO_SPACESHIP_OPERATOR)
target_precompile_headers(halfway_vk PUBLIC <vulkan/vulkan_raii.hpp>)
