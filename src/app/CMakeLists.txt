# app: the `halfway` command line, the only place that maps errors to exit codes.
add_executable(halfway main.cpp render_command.cpp devices_command.cpp cli_options.cpp
  output_paths.cpp compare_command.cpp validate_command.cpp gallery_command.cpp gallery_sheet.cpp
  bench_command.cpp bench/plan.cpp bench/results.cpp bench/report.cpp version.cpp data_dir.cpp
  split.cpp probe_command.cpp shader_names_command.cpp exercise_command.cpp
  exercise/exercises.cpp exercise/grader.cpp exercise/live_check.cpp)
target_link_libraries(halfway PRIVATE halfway_render halfway_compose halfway_validate halfway_reference CLI11::CLI11 nlohmann_json::nlohmann_json)

# `halfway --version`: the commit and glslang's version, found at configure time into
# build_info.h. CMake configures again when HEAD or the branch it names moves, so the commit
# stays that of the sources built (uncommitted changes are not marked).
find_package(Git QUIET)
set(HALFWAY_GIT_COMMIT unknown)
if(GIT_EXECUTABLE)
  execute_process(COMMAND ${GIT_EXECUTABLE} rev-parse --short HEAD
    WORKING_DIRECTORY ${CMAKE_SOURCE_DIR} RESULT_VARIABLE git_result
    OUTPUT_VARIABLE git_commit OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
  if(git_result EQUAL 0 AND NOT git_commit STREQUAL "")
    set(HALFWAY_GIT_COMMIT ${git_commit})
    execute_process(COMMAND ${GIT_EXECUTABLE} symbolic-ref -q HEAD
      WORKING_DIRECTORY ${CMAKE_SOURCE_DIR} OUTPUT_VARIABLE git_branch
      OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
    foreach(ref HEAD packed-refs ${git_branch})
      execute_process(COMMAND ${GIT_EXECUTABLE} rev-parse --git-path ${ref}
        WORKING_DIRECTORY ${CMAKE_SOURCE_DIR} OUTPUT_VARIABLE ref_file
        OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
      get_filename_component(ref_file "${ref_file}" ABSOLUTE BASE_DIR ${CMAKE_SOURCE_DIR})
      if(EXISTS "${ref_file}")
        set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS "${ref_file}")
      endif()
    endforeach()
  endif()
endif()
# "Glslang Version: 11:12.0.0" is SPIR-V generator 11, glslang 12.0.0.
execute_process(COMMAND ${GLSLANG_VALIDATOR} --version OUTPUT_VARIABLE glslang_text ERROR_QUIET)
if(glslang_text MATCHES "Glslang Version: [0-9]+:([0-9][0-9A-Za-z.-]*)")
  set(HALFWAY_GLSLANG_VERSION ${CMAKE_MATCH_1})
else()
  set(HALFWAY_GLSLANG_VERSION unknown)
endif()
configure_file(build_info.h.in ${CMAKE_CURRENT_BINARY_DIR}/build_info.h @ONLY)
# report.md's prose built in (the installed binary reads no file for it); CMake configures
# again when the template changes.
file(READ bench/report_template.md HALFWAY_BENCH_REPORT_TEMPLATE)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS bench/report_template.md)
configure_file(bench/report_template.h.in ${CMAKE_CURRENT_BINARY_DIR}/bench_report_template.h
               @ONLY)
target_include_directories(halfway PRIVATE ${CMAKE_CURRENT_BINARY_DIR})
find_package(SPIRV-Tools CONFIG REQUIRED)
target_link_libraries(halfway PRIVATE SPIRV-Tools-static)
set_target_properties(halfway PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
# The device-against-reference comparison, shared by `halfway compare` and the device tests.
add_library(halfway_comparison STATIC comparison.cpp)
target_link_libraries(halfway_comparison PUBLIC halfway_render halfway_reference)
target_link_libraries(halfway PRIVATE halfway_comparison)
# GLFW only here: the window is an app concern, render/ and vk/ never see it.
find_package(glfw3 CONFIG REQUIRED)
target_sources(halfway PRIVATE window_command.cpp window/surface.cpp window/keys.cpp
  window/controls.cpp window/single_view.cpp window/split_view.cpp window/panel.cpp
  window/probe_view.cpp window/shot_writer.cpp window/window_loop.cpp window/test_faults.cpp
  window/shader_reload.cpp window/cache_warmer.cpp)
# GLFW after libimgui.a (from halfway_overlay), whose GLFW backend the panel uses.
target_link_libraries(halfway PRIVATE halfway_present halfway_overlay glfw)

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
# What a learner's shader includes, and halfway's own dialect's example.
install(FILES ${CMAKE_SOURCE_DIR}/shaders/halfway.glsl ${CMAKE_SOURCE_DIR}/shaders/halfway.frag
              ${CMAKE_SOURCE_DIR}/shaders/shading.h
        DESTINATION ${CMAKE_INSTALL_DATADIR}/halfway/shaders)
# The exercises' starters and known mistakes (app/exercise/exercises.h).
install(DIRECTORY ${CMAKE_SOURCE_DIR}/exercises/ DESTINATION ${CMAKE_INSTALL_DATADIR}/halfway/exercises)
