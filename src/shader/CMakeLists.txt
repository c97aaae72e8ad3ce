# shader: SPIR-V modules as data — reading, specializing and validating with SPIRV-Tools.
# Knows no Vulkan device.
find_package(SPIRV-Tools-opt CONFIG REQUIRED)
add_library(halfway_shader STATIC spirv.cpp reflect.cpp)
target_link_libraries(halfway_shader PUBLIC halfway_base PRIVATE SPIRV-Tools-opt SPIRV-Tools-static)
