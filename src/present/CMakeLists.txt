# present: the swapchain, frames in flight, submit/present and screenshots, over render/.
add_library(halfway_present STATIC swapchain.cpp presenter.cpp)
target_link_libraries(halfway_present PUBLIC halfway_render)
