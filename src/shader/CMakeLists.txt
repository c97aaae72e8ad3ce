# shader: SPIR-V modules as data — reading, specializing and validating with SPIRV-Tools,
# reflecting with SPIRV-Cross — and GLSL compiled at run time by glslang. Knows no Vulkan device.
find_package(SPIRV-Tools-opt CONFIG REQUIRED)
# Debian's libspirv-cross-c-shared-dev ships SPIRV-Cross's static C++ libraries too; the core one
# holds the reflection.
find_package(spirv_cross_core CONFIG REQUIRED)
# glslang's config names Threads::Threads without finding it.
find_package(Threads REQUIRED)
find_package(glslang CONFIG REQUIRED)
add_library(halfway_shader STATIC spirv.cpp reflect.cpp glsl.cpp named_interface.cpp)
target_link_libraries(halfway_shader PUBLIC halfway_base
  PRIVATE SPIRV-Tools-opt SPIRV-Tools-static spirv-cross-core
          glslang::glslang glslang::SPIRV glslang::glslang-default-resource-limits)
