# base: the error type and small utilities every module may use. Knows no Vulkan.
add_library(halfway_base INTERFACE)
target_include_directories(halfway_base INTERFACE ${CMAKE_SOURCE_DIR}/src)
target_compile_features(halfway_base INTERFACE cxx_std_20)
