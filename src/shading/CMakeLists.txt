# shading: the header shared by GLSL and C++ (shaders/shading.h, shaders/gpu_layout.h).
add_library(halfway_shading INTERFACE)
target_include_directories(halfway_shading INTERFACE ${CMAKE_SOURCE_DIR}/shaders)
target_link_libraries(halfway_shading INTERFACE glm::glm)
