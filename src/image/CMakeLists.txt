# image: PNG/JPEG/EXR files, the procedural textures, drawing on the CPU. Knows no Vulkan.
add_library(halfway_image STATIC io.cpp procedural.cpp draw.cpp)
target_link_libraries(halfway_image PUBLIC halfway_base PRIVATE PkgConfig::STB OpenEXR::OpenEXR OpenEXR::OpenEXRCore)
