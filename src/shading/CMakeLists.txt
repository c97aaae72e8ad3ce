# shading: the header shared by GLSL and C++ (shaders/shading.h, shaders/gpu_layout.h), and the
# mapping of the scene's enumerations onto its constants.
add_library(halfway_shading INTERFACE)
target_include_directories(halfway_shading INTERFACE ${CMAKE_SOURCE_DIR}/shaders ${CMAKE_SOURCE_DIR}/src)
target_link_libraries(halfway_shading INTERFACE glm::glm)
