# present: what the window loop presents through: a surface's swapchain, or shared memory put
# into an X11 window (Xlib and MIT-SHM); frames in flight, submit/present and screenshots.
find_package(X11 REQUIRED)
if(NOT TARGET X11::Xext)
  message(FATAL_ERROR "present/ needs libXext (Debian: libxext-dev) for MIT-SHM")
endif()
add_library(halfway_present STATIC presenter.cpp swapchain.cpp swapchain_presenter.cpp
  shm_presenter.cpp)
target_link_libraries(halfway_present PUBLIC halfway_render PRIVATE X11::X11 X11::Xext)
