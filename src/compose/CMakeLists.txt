# compose: the split view's images, two renders side by side and their difference map; on the
# CPU (`render --split`) and into a frame of the window (over two live renderers).
add_library(halfway_compose STATIC split_image.cpp split_frame.cpp)
target_link_libraries(halfway_compose PUBLIC halfway_render halfway_image)
