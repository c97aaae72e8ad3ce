# shader: SPIR-V modules as data — reading, specializing and validating with SPIRV-Tools,
# reflecting with SPIRV-Cross. Knows no Vulkan device.
find_package(SPIRV-Tools-opt CONFIG REQUIRED)
# Debian's libspirv-cross-c-shared-dev ships SPIRV-Cross's static C++ libraries too; the core one
# holds the reflection.
find_package(spirv_cross_core CONFIG REQUIRED)
add_library(halfway_shader STATIC spirv.cpp reflect.cpp)
target_link_libraries(halfway_shader PUBLIC halfway_base PRIVATE SPIRV-Tools-opt SPIRV-Tools-static
                                                          spirv-cross-core)
