# libFuzzer targets for the scene and texture loaders and the GLSL compiler: a project of its own,
# built with clang only, from just the scene, image and shader sources (the renderer needs neither
# clang nor ASan here).
#   cmake -S tests/fuzz -B build-fuzz -G Ninja -DCMAKE_CXX_COMPILER=clang++
cmake_minimum_required(VERSION 3.25)
project(halfway_fuzz LANGUAGES CXX)

if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "the fuzz targets need clang (libFuzzer): -DCMAKE_CXX_COMPILER=clang++")
endif()
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "" FORCE)
endif()
# The loaders are instrumented with the sanitizers too: that is where the bugs would be.
add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined)
add_link_options(-fsanitize=fuzzer,address,undefined)

set(HALFWAY_SRC ${CMAKE_CURRENT_SOURCE_DIR}/../../src)
find_package(glm CONFIG REQUIRED)
find_package(nlohmann_json CONFIG REQUIRED)
find_package(OpenEXR CONFIG REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(STB REQUIRED IMPORTED_TARGET stb)

add_library(fuzz_scene STATIC ${HALFWAY_SRC}/scene/scene.cpp ${HALFWAY_SRC}/scene/json_reader.cpp)
target_include_directories(fuzz_scene PUBLIC ${HALFWAY_SRC} ${HALFWAY_SRC}/../shaders)
target_link_libraries(fuzz_scene PUBLIC glm::glm PRIVATE nlohmann_json::nlohmann_json)
add_library(fuzz_image STATIC ${HALFWAY_SRC}/image/io.cpp ${HALFWAY_SRC}/image/procedural.cpp)
target_include_directories(fuzz_image PUBLIC ${HALFWAY_SRC})
target_link_libraries(fuzz_image PRIVATE PkgConfig::STB OpenEXR::OpenEXR OpenEXR::OpenEXRCore)

add_executable(scene_fuzzer scene_fuzzer.cpp)
target_link_libraries(scene_fuzzer PRIVATE fuzz_scene)
add_executable(texture_fuzzer texture_fuzzer.cpp)
target_link_libraries(texture_fuzzer PRIVATE fuzz_image)

# The shader library's sources over Debian's glslang, SPIRV-Tools and SPIRV-Cross. Those are not
# instrumented: ASan sees their crashes and their misuse of the allocator, not every bad read or
# write inside them.
find_package(SPIRV-Tools-opt CONFIG REQUIRED)
find_package(spirv_cross_core CONFIG REQUIRED)
find_package(Threads REQUIRED) # glslang's config names Threads::Threads without finding it
find_package(glslang CONFIG REQUIRED)
# The names check and relocation of a learner's module too (render/shader_names.cpp knows no
# Vulkan).
add_library(fuzz_shader STATIC ${HALFWAY_SRC}/shader/spirv.cpp ${HALFWAY_SRC}/shader/reflect.cpp
                               ${HALFWAY_SRC}/shader/glsl.cpp ${HALFWAY_SRC}/shader/named_interface.cpp
                               ${HALFWAY_SRC}/render/shader_names.cpp)
target_include_directories(fuzz_shader PUBLIC ${HALFWAY_SRC} ${HALFWAY_SRC}/../shaders)
# Debian builds glslang without RTTI, and UBSan's vptr check needs the typeinfo of TShader and
# TProgram; the other checks stay.
set_source_files_properties(${HALFWAY_SRC}/shader/glsl.cpp PROPERTIES COMPILE_OPTIONS
                            -fno-sanitize=vptr)
target_link_libraries(fuzz_shader PRIVATE SPIRV-Tools-opt SPIRV-Tools-static spirv-cross-core
                                          glslang::glslang glslang::SPIRV
                                          glslang::glslang-default-resource-limits)
add_executable(glsl_fuzzer glsl_fuzzer.cpp)
target_link_libraries(glsl_fuzzer PRIVATE fuzz_shader)
