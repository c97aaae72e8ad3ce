# app: the `halfway` command line, the only place that maps errors to exit codes.
add_executable(halfway main.cpp render_command.cpp devices_command.cpp cli_options.cpp
  compare_command.cpp validate_command.cpp gallery_command.cpp gallery_sheet.cpp bench_command.cpp bench_copy.cpp
  data_dir.cpp)
target_link_libraries(halfway PRIVATE halfway_render halfway_reference CLI11::CLI11 nlohmann_json::nlohmann_json)
set_target_properties(halfway PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
# The device-against-reference comparison, shared by `halfway compare` and the device tests.
add_library(halfway_comparison STATIC comparison.cpp)
target_link_libraries(halfway_comparison PUBLIC halfway_render halfway_reference)
target_link_libraries(halfway PRIVATE halfway_comparison)
# GLFW only here: the window is an app concern, render/ and vk/ never see it.
find_package(glfw3 CONFIG REQUIRED)
target_sources(halfway PRIVATE window_command.cpp window/surface.cpp window/controls.cpp)
target_link_libraries(halfway PRIVATE glfw)

# Installed: bin/halfway (SPIR-V built in) and share/halfway/ with the seed scenes and the plot
# script, found relative to the executable (app/data_dir.h); the build tree's binary uses the
# source tree.
include(GNUInstallDirs)
file(RELATIVE_PATH HALFWAY_DATA_RELATIVE ${CMAKE_INSTALL_FULL_BINDIR}
     ${CMAKE_INSTALL_FULL_DATADIR}/halfway)
set_source_files_properties(data_dir.cpp PROPERTIES COMPILE_DEFINITIONS
  "HALFWAY_DATA_RELATIVE=\"${HALFWAY_DATA_RELATIVE}\";HALFWAY_SOURCE_TREE=\"${CMAKE_SOURCE_DIR}\";HALFWAY_BUILD_BINARY_DIR=\"${CMAKE_BINARY_DIR}\"")
install(TARGETS halfway RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY ${CMAKE_SOURCE_DIR}/scenes/ DESTINATION ${CMAKE_INSTALL_DATADIR}/halfway/scenes)
install(PROGRAMS ${CMAKE_SOURCE_DIR}/tools/plot_bench.py DESTINATION ${CMAKE_INSTALL_DATADIR}/halfway)
