# overlay: Dear ImGui's draw data recorded into a frame's target after its passes, over vk/.
# Debian's libimgui-dev builds the GLFW and Vulkan backends into libimgui.a (app/ uses the GLFW
# one); GLOBAL so that app/ links the same imported target.
pkg_check_modules(IMGUI REQUIRED IMPORTED_TARGET GLOBAL imgui)
add_library(halfway_overlay STATIC overlay.cpp)
# libimgui.a calls the Vulkan loader directly: the loader after it on the link line.
target_link_libraries(halfway_overlay PUBLIC halfway_vk halfway_image PkgConfig::IMGUI Vulkan::Vulkan)
