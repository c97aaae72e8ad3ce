# app: the `halfway` command line, the only place that maps errors to exit codes.
add_executable(halfway main.cpp render_command.cpp devices_command.cpp cli_options.cpp
  output_paths.cpp compare_command.cpp validate_command.cpp gallery_command.cpp gallery_sheet.cpp
  bench_command.cpp bench_copy.cpp)
target_link_libraries(halfway PRIVATE halfway_render halfway_reference CLI11::CLI11 nlohmann_json::nlohmann_json)
set_target_properties(halfway PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
# The device-against-reference comparison, shared by `halfway compare` and the device tests.
add_library(halfway_comparison STATIC comparison.cpp)
target_link_libraries(halfway_comparison PUBLIC halfway_render halfway_reference)
target_link_libraries(halfway PRIVATE halfway_comparison)
target_compile_definitions(halfway PRIVATE HALFWAY_SCENE_DIR="${CMAKE_SOURCE_DIR}/scenes"
  HALFWAY_TOOLS_DIR="${CMAKE_SOURCE_DIR}/tools")
# GLFW only here: the window is an app concern, render/ and vk/ never see it.
find_package(glfw3 CONFIG REQUIRED)
target_sources(halfway PRIVATE window_command.cpp window/surface.cpp window/controls.cpp)
target_link_libraries(halfway PRIVATE glfw)
