# image: PNG/JPEG/EXR files and the procedural textures. Knows no Vulkan.
add_library(halfway_image STATIC io.cpp procedural.cpp)
target_link_libraries(halfway_image PUBLIC halfway_base PRIVATE PkgConfig::STB OpenEXR::OpenEXR OpenEXR::OpenEXRCore)
