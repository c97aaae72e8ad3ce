# Tests: GoogleTest suites per module, plus command-line and SPIR-V checks. Every test that
# renders runs on lavapipe (pinned through its ICD file) with the validation layer on.
find_package(GTest CONFIG REQUIRED)
include(GoogleTest)

set(HALFWAY_LAVAPIPE_ICD /usr/share/vulkan/icd.d/lvp_icd.x86_64.json)
set(HALFWAY_TEST_ENV
    VK_ICD_FILENAMES=${HALFWAY_LAVAPIPE_ICD}
    HALFWAY_VALIDATION=1
    HALFWAY_SOURCE_DIR=${CMAKE_SOURCE_DIR}
    HALFWAY_BUILD_DIR=${CMAKE_BINARY_DIR})

# Tests that keep every core busy (the CPU reference at large sizes, lavapipe's threads,
# libFuzzer) claim all of the machine's cores (PROCESSORS): under ctest -j they run alone
# rather than at half speed beside others (tools/test runs as many tests as there are cores).
cmake_host_system_information(RESULT HALFWAY_CORES QUERY NUMBER_OF_LOGICAL_CORES)
set(HALFWAY_ALL_CORES PROCESSORS ${HALFWAY_CORES})

# LONG: a gtest filter of the tests that take minutes; they carry the CTest label `long`
# (`ctest -LE long` skips them, .ci/run runs them). PROPERTIES: more CTest properties of every
# test of the executable (single values). The environment is set after discovery
# (gtest_environment.cmake below): gtest_discover_tests' PROPERTIES keep only the first item of
# a list value, so HALFWAY_VALIDATION=1 and the rest never reached these tests.
function(halfway_add_gtest name)
  cmake_parse_arguments(arg "" "LONG" "SOURCES;LIBS;PROPERTIES" ${ARGN})
  add_executable(${name} ${arg_SOURCES})
  target_link_libraries(${name} PRIVATE ${arg_LIBS} GTest::gtest GTest::gtest_main)
  if(arg_LONG)
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 TEST_FILTER "-${arg_LONG}"
                         TEST_LIST ${name}_TESTS PROPERTIES ${arg_PROPERTIES})
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 TEST_FILTER "${arg_LONG}"
                         TEST_LIST ${name}_LONG_TESTS
                         PROPERTIES ${arg_PROPERTIES} LABELS long TIMEOUT 3000)
    set_property(GLOBAL APPEND PROPERTY HALFWAY_GTEST_LISTS ${name}_TESTS ${name}_LONG_TESTS)
  else()
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 TEST_LIST ${name}_TESTS
                         PROPERTIES ${arg_PROPERTIES})
    set_property(GLOBAL APPEND PROPERTY HALFWAY_GTEST_LISTS ${name}_TESTS)
  endif()
endfunction()

if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/scene_test.cpp)
  halfway_add_gtest(scene_test SOURCES scene_test.cpp LIBS halfway_scene)
endif()
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/image_test.cpp)
  halfway_add_gtest(image_test SOURCES image_test.cpp LIBS halfway_image)
endif()
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/reference_test.cpp)
  halfway_add_gtest(reference_test SOURCES reference_test.cpp LIBS halfway_reference halfway_shading)
endif()

halfway_add_gtest(spirv_test SOURCES spirv_test.cpp LIBS halfway_shader)
# The run-time GLSL compiler: LearnOpenGL's dialect, messages, #include, one layout for a program.
halfway_add_gtest(glsl_test SOURCES glsl_test.cpp LIBS halfway_shader)

# The window's key table against H's help, --keys and docs/window.md (no window, no device).
find_package(glfw3 CONFIG REQUIRED)
halfway_add_gtest(keys_test SOURCES keys_test.cpp ${CMAKE_SOURCE_DIR}/src/app/window/keys.cpp
                  LIBS halfway_scene glfw)
target_compile_definitions(keys_test PRIVATE HALFWAY_TEST_SOURCE_DIR="${CMAKE_SOURCE_DIR}")

# The documentation against the code: scene-format.md and cli.md name every value the loader
# accepts; every relative link in README.md and docs/ resolves.
halfway_add_gtest(docs_test SOURCES docs_test.cpp LIBS halfway_scene nlohmann_json::nlohmann_json)
target_compile_definitions(docs_test PRIVATE HALFWAY_TEST_SOURCE_DIR="${CMAKE_SOURCE_DIR}")

# SPIR-V: the committed modules are current and valid.
add_test(NAME spirv_stale COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/spirv_stale.sh ${CMAKE_SOURCE_DIR}
         ${HALFWAY_SPIRV_DIR} ${GLSLANG_VALIDATOR})
set_tests_properties(spirv_stale PROPERTIES SKIP_RETURN_CODE 77)
add_test(NAME spirv_val COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/spirv_val.sh ${SPIRV_VAL}
         ${CMAKE_SOURCE_DIR}/spirv ${HALFWAY_SPIRV_DIR})

# Rendering on lavapipe against the CPU reference.
add_library(halfway_device_fixture STATIC device_fixture.cpp)
target_link_libraries(halfway_device_fixture PUBLIC halfway_comparison nlohmann_json::nlohmann_json GTest::gtest)
target_compile_definitions(halfway_device_fixture PUBLIC HALFWAY_TEST_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
  HALFWAY_TEST_BINARY_DIR="${CMAKE_BINARY_DIR}")
halfway_add_gtest(render_test SOURCES render_test.cpp LIBS halfway_device_fixture)
# Specular and normal maps: the built-in wood maps, the reference, the device against it.
halfway_add_gtest(maps_test SOURCES maps_test.cpp LIBS halfway_device_fixture)
# The settings' tables, the lecture's two mistakes and the views, against the reference.
halfway_add_gtest(settings_test SOURCES settings_test.cpp LIBS halfway_device_fixture)
halfway_add_gtest(live_test SOURCES live_test.cpp LIBS halfway_device_fixture)
# The window's cache warmer against Mesa's shader cache (its own devices and cache folder).
# Alone under ctest -j: whether the cache held a draw's code is told by the draw's time.
halfway_add_gtest(cache_warmer_test SOURCES cache_warmer_test.cpp
                  ${CMAKE_SOURCE_DIR}/src/app/window/cache_warmer.cpp LIBS halfway_render
                  PROPERTIES ${HALFWAY_ALL_CORES})
target_compile_definitions(cache_warmer_test PRIVATE HALFWAY_TEST_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
# The contract's hard cases (scenes/hard/): finite, within the tolerances, validation silent.
halfway_add_gtest(hard_cases_test SOURCES hard_cases_test.cpp LIBS halfway_device_fixture)

# The command line: exit codes, messages, no half-written output.
halfway_add_gtest(cli_test SOURCES cli_test.cpp LIBS)
target_compile_definitions(cli_test PRIVATE HALFWAY_BINARY="$<TARGET_FILE:halfway>")
add_dependencies(cli_test halfway)
# The pixel probe and the cut-off mask against closed forms and the reference; `halfway probe`.
halfway_add_gtest(probe_test SOURCES probe_test.cpp
  LIBS halfway_reference nlohmann_json::nlohmann_json)
target_compile_definitions(probe_test PRIVATE HALFWAY_BINARY="$<TARGET_FILE:halfway>"
  HALFWAY_TEST_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
add_dependencies(probe_test halfway)
halfway_add_gtest(gamma_test SOURCES gamma_test.cpp LIBS halfway_device_fixture)
# The bench's analysis (compiled from the command's sources: bench is part of the executable).
halfway_add_gtest(bench_results_test SOURCES bench_results_test.cpp
  ${CMAKE_SOURCE_DIR}/src/app/bench/results.cpp ${CMAKE_SOURCE_DIR}/src/app/bench/plan.cpp
  LIBS halfway_reference halfway_shading)
target_include_directories(bench_results_test PRIVATE ${CMAKE_SOURCE_DIR}/src)
# The opt-in approximations (srgb-near, after-filter, the fast curves) against their bounds.
halfway_add_gtest(approximation_test SOURCES approximation_test.cpp LIBS halfway_device_fixture)

# `halfway compare`: exit codes, --report and --diff.
halfway_add_gtest(compare_cli_test SOURCES compare_cli_test.cpp LIBS halfway_image nlohmann_json::nlohmann_json)
target_compile_definitions(compare_cli_test PRIVATE HALFWAY_BINARY="$<TARGET_FILE:halfway>"
  HALFWAY_SOURCE="${CMAKE_SOURCE_DIR}")
add_dependencies(compare_cli_test halfway)

# `halfway render --split`: each half equals its side rendered alone; the difference map.
halfway_add_gtest(split_test SOURCES split_test.cpp LIBS halfway_image)
target_compile_definitions(split_test PRIVATE HALFWAY_BINARY="$<TARGET_FILE:halfway>"
  HALFWAY_SOURCE="${CMAKE_SOURCE_DIR}")
add_dependencies(split_test halfway)

# A learner's shader (--fragment, --vertex): equal to the built-in render, bad shaders named
# line by line, NaN counted, a frame that never ends given up on; validate of GLSL.
halfway_add_gtest(your_shader_test SOURCES your_shader_test.cpp LIBS halfway_image)
target_compile_definitions(your_shader_test PRIVATE HALFWAY_BINARY="$<TARGET_FILE:halfway>"
  HALFWAY_SOURCE="${CMAKE_SOURCE_DIR}")
add_dependencies(your_shader_test halfway)

# The exercises: starters fail, solutions pass, every known mistake is named, the cache serves a
# second check, bad shaders are refused.
halfway_add_gtest(exercise_test SOURCES exercise_test.cpp LIBS halfway_image
  nlohmann_json::nlohmann_json)
target_compile_definitions(exercise_test PRIVATE HALFWAY_BINARY="$<TARGET_FILE:halfway>"
  HALFWAY_SOURCE="${CMAKE_SOURCE_DIR}")
add_dependencies(exercise_test halfway)

# The installed halfway on its own: `cmake --install` into a temporary prefix that is then moved,
# run with the source and build trees hidden (tests/install_test.sh). bench_smoke is the
# installed binary's `halfway bench --quick`: its three files with finite error figures (not a
# timing), the plot drawn by the installed script.
string(MD5 build_hash ${CMAKE_BINARY_DIR})
set(HALFWAY_INSTALL_TEST_DIR /tmp/halfway_install_test_${build_hash})
set(install_test ${CMAKE_CURRENT_SOURCE_DIR}/install_test.sh)
add_test(NAME install_setup
         COMMAND ${install_test} setup ${HALFWAY_INSTALL_TEST_DIR} ${CMAKE_COMMAND} ${CMAKE_BINARY_DIR})
add_test(NAME install_cleanup COMMAND ${install_test} clean ${HALFWAY_INSTALL_TEST_DIR})
add_test(NAME installed_runs
         COMMAND ${install_test} run ${HALFWAY_INSTALL_TEST_DIR} ${CMAKE_SOURCE_DIR} ${CMAKE_BINARY_DIR})
add_test(NAME bench_smoke
         COMMAND ${install_test} bench ${HALFWAY_INSTALL_TEST_DIR} ${CMAKE_SOURCE_DIR} ${CMAKE_BINARY_DIR})
set_tests_properties(install_setup PROPERTIES FIXTURES_SETUP halfway_installed)
set_tests_properties(install_cleanup PROPERTIES FIXTURES_CLEANUP halfway_installed)
set_tests_properties(installed_runs bench_smoke PROPERTIES FIXTURES_REQUIRED halfway_installed
                     ENVIRONMENT "${HALFWAY_TEST_ENV}" TIMEOUT 120)
set_tests_properties(bench_smoke PROPERTIES ${HALFWAY_ALL_CORES})

# `halfway gallery`: every sheet at its size, index.md, the measured exponent ratios, banding.
halfway_add_gtest(gallery_test SOURCES gallery_test.cpp LIBS halfway_image
                  PROPERTIES ${HALFWAY_ALL_CORES})
target_compile_definitions(gallery_test PRIVATE HALFWAY_BINARY="$<TARGET_FILE:halfway>")
add_dependencies(gallery_test halfway)
# The committed docs/gallery/ is what the gallery makes now, within one code a sheet.
halfway_add_gtest(gallery_stale_test SOURCES gallery_stale_test.cpp LIBS halfway_image
                  PROPERTIES ${HALFWAY_ALL_CORES})
target_compile_definitions(gallery_stale_test PRIVATE HALFWAY_BINARY="$<TARGET_FILE:halfway>"
  HALFWAY_TEST_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
add_dependencies(gallery_stale_test halfway)

# `halfway window` under its own Xvfb (started and stopped by the test).
halfway_add_gtest(window_test SOURCES window_test.cpp LIBS halfway_image)
target_compile_definitions(window_test PRIVATE HALFWAY_BINARY="$<TARGET_FILE:halfway>"
  HALFWAY_TEST_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
add_dependencies(window_test halfway)
# The window's panel (Dear ImGui) under its own Xvfb: drawn, kept out of --screenshot, F1.
halfway_add_gtest(panel_test SOURCES panel_test.cpp LIBS halfway_image nlohmann_json::nlohmann_json)
target_compile_definitions(panel_test PRIVATE HALFWAY_BINARY="$<TARGET_FILE:halfway>"
  HALFWAY_TEST_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
add_dependencies(panel_test halfway)

# `halfway validate`: fixtures are compiled at test time from edited copies of the shaders and
# from GLSL of the test's own; the --variants sweep at strength 3 is `long` (the pairwise one
# and the full products of the small modules are not).
halfway_add_gtest(validate_test SOURCES validate_test.cpp LIBS nlohmann_json::nlohmann_json
                  LONG "ValidateTest.VariantsCoverEveryTripleAndCoupledCombination")
target_compile_definitions(validate_test PRIVATE HALFWAY_BINARY="$<TARGET_FILE:halfway>"
  HALFWAY_SPIRV_DIR="${HALFWAY_SPIRV_DIR}" HALFWAY_SHADER_DIR="${CMAKE_SOURCE_DIR}/shaders"
  HALFWAY_GLSLANG="${GLSLANG_VALIDATOR}")
add_dependencies(validate_test halfway)
# The covering arrays the sweep runs, as a pure function of the choice lists.
halfway_add_gtest(covering_test SOURCES covering_test.cpp LIBS halfway_validate)

# Seeded random scenes at the ends of the scene format's ranges against the reference.
halfway_add_gtest(property_test SOURCES property_test.cpp LIBS halfway_device_fixture)
# Mutated scenes and textures load or are refused with BadInput, quickly, without crashing.
halfway_add_gtest(mutation_test SOURCES mutation_test.cpp
  LIBS halfway_scene halfway_image nlohmann_json::nlohmann_json PkgConfig::STB)
target_compile_definitions(mutation_test PRIVATE HALFWAY_TEST_SOURCE_DIR="${CMAKE_SOURCE_DIR}")

# libFuzzer targets of the loaders, when clang++ is there (tools/setup installs it): a project
# of their own (tests/fuzz: clang, ASan, UBSan), each run briefly here from the committed seeds.
find_program(HALFWAY_CLANGXX NAMES clang++ clang++-14)
option(HALFWAY_FUZZ "Build the libFuzzer targets when clang++ is found" ON)
if(HALFWAY_FUZZ AND HALFWAY_CLANGXX)
  include(ExternalProject)
  set(HALFWAY_FUZZ_DIR ${CMAKE_BINARY_DIR}/fuzz)
  ExternalProject_Add(halfway_fuzz
    SOURCE_DIR ${CMAKE_CURRENT_SOURCE_DIR}/fuzz
    BINARY_DIR ${HALFWAY_FUZZ_DIR}
    CMAKE_ARGS -DCMAKE_CXX_COMPILER=${HALFWAY_CLANGXX} -DCMAKE_BUILD_TYPE=RelWithDebInfo
    BUILD_ALWAYS ON
    INSTALL_COMMAND ""
    BUILD_BYPRODUCTS ${HALFWAY_FUZZ_DIR}/scene_fuzzer ${HALFWAY_FUZZ_DIR}/texture_fuzzer
                     ${HALFWAY_FUZZ_DIR}/glsl_fuzzer)
  set(run_fuzzer ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/run_fuzzer.sh)
  add_test(NAME fuzz_scene COMMAND ${run_fuzzer} ${HALFWAY_FUZZ_DIR}/scene_fuzzer 20000
           ${HALFWAY_FUZZ_DIR}/artifacts/scene ${CMAKE_SOURCE_DIR}/scenes ${CMAKE_SOURCE_DIR}/scenes/hard)
  add_test(NAME fuzz_texture COMMAND ${run_fuzzer} ${HALFWAY_FUZZ_DIR}/texture_fuzzer 1000
           ${HALFWAY_FUZZ_DIR}/artifacts/texture ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/corpus/texture)
  # glslang takes far longer per input than the JSON reader: fewer runs (about 30 s on 2 cores).
  add_test(NAME fuzz_glsl COMMAND ${run_fuzzer} ${HALFWAY_FUZZ_DIR}/glsl_fuzzer 10000
           ${HALFWAY_FUZZ_DIR}/artifacts/glsl ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/corpus/glsl)
  set_tests_properties(fuzz_scene fuzz_texture fuzz_glsl PROPERTIES TIMEOUT 300 ${HALFWAY_ALL_CORES})
else()
  message(STATUS "halfway: no clang++, so no libFuzzer targets (tests/fuzz/README.md)")
endif()

# The environment of every discovered GoogleTest test, included by CTest after the lists of
# discovered tests.
get_property(gtest_lists GLOBAL PROPERTY HALFWAY_GTEST_LISTS)
set(content "# Generated by tests/CMakeLists.txt: HALFWAY_TEST_ENV on every GoogleTest test.\n")
foreach(list IN LISTS gtest_lists)
  string(APPEND content "foreach(test IN LISTS ${list})\n"
         "  set_tests_properties(\"\${test}\" PROPERTIES ENVIRONMENT \"${HALFWAY_TEST_ENV}\")\n"
         "endforeach()\n")
endforeach()
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/gtest_environment.cmake "${content}")
set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES
             ${CMAKE_CURRENT_BINARY_DIR}/gtest_environment.cmake)
