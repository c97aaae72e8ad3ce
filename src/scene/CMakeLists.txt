# scene: the scene file and the camera. Knows no Vulkan.
add_library(halfway_scene STATIC scene.cpp json_reader.cpp)
target_link_libraries(halfway_scene PUBLIC halfway_base halfway_shading glm::glm PRIVATE nlohmann_json::nlohmann_json)
