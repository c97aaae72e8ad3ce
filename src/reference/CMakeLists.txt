# reference: the double-precision CPU renderer and the error figures. Knows no Vulkan.
find_package(Threads REQUIRED)
add_library(halfway_reference STATIC reference.cpp compare.cpp visibility_margin.cpp probe.cpp)
target_link_libraries(halfway_reference PUBLIC halfway_scene halfway_image
                      PRIVATE halfway_shading Threads::Threads)
