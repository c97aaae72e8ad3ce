# halfway: a Vulkan forward renderer for Blinn-Phong vs Phong and gamma-correct lighting.
cmake_minimum_required(VERSION 3.25)
project(halfway LANGUAGES CXX C VERSION 0.1.0)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "" FORCE)
endif()
# Designated initializers leave defaulted fields out on purpose (Vulkan structs especially).
add_compile_options(-Wall -Wextra -Wno-missing-field-initializers)
# GCC 12 at -O3 reports overlapping or oversized copies inside libstdc++'s own string code
# for `"text" + std::string` (GCC bugs 105329, 105651, fixed in 13; -Warray-bounds on the same
# memcpy in vk/context.cpp): false positives about the
# library, not about halfway, so they are off for GCC 12 only.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_GREATER_EQUAL 12
   AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
  add_compile_options(-Wno-restrict -Wno-stringop-overflow -Wno-array-bounds)
endif()
# Warnings are errors where the project checks itself (tools/test, .ci/run), not in a user's
# build: another compiler's or version's new warning must not stop an install.
option(HALFWAY_WERROR "Treat compiler warnings as errors (tools/test and CI turn it on)" OFF)
if(HALFWAY_WERROR)
  add_compile_options(-Werror)
endif()

find_package(Vulkan REQUIRED)
find_package(glm CONFIG REQUIRED)
find_package(nlohmann_json CONFIG REQUIRED)
find_package(OpenEXR CONFIG REQUIRED)
find_package(CLI11 CONFIG REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(STB REQUIRED IMPORTED_TARGET stb)
find_program(GLSLANG_VALIDATOR glslangValidator REQUIRED)
find_program(SPIRV_VAL spirv-val REQUIRED)

include(cmake/Shaders.cmake)
add_subdirectory(shaders)
add_subdirectory(src)

include(CTest)
if(BUILD_TESTING)
  add_subdirectory(tests)
endif()
