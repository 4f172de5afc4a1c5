cmake_minimum_required(VERSION 3.25)
project(SkinGraph VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()

find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  set(CMAKE_CXX_COMPILER_LAUNCHER "${CCACHE_PROGRAM}")
endif()

option(SKINGRAPH_BUILD_TESTS "Build the GoogleTest suite" ON)
option(SKINGRAPH_BUILD_BENCH "Build the Google Benchmark programs" ON)
# libFuzzer targets (tests/fuzz/): configure a separate build with clang and
# this on; scripts/fuzz.sh does it.
option(SKINGRAPH_FUZZ "Build the libFuzzer targets (clang; everything instrumented)" OFF)

# Our own code is built with warnings as errors-in-spirit: -Wall -Wextra, and
# third-party headers are included as SYSTEM so their warnings do not count.
add_library(skingraph_warnings INTERFACE)
target_compile_options(skingraph_warnings INTERFACE -Wall -Wextra -Wpedantic)
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  target_compile_options(skingraph_warnings INTERFACE -Wshadow=local)
else()
  target_compile_options(skingraph_warnings INTERFACE -Wshadow-uncaptured-local)
endif()
# Our code never reads errno after maths calls nor traps on floating-point
# exceptions; without these GCC keeps branches around every sqrt and compare,
# which stops per-pixel loops from vectorising. (Results are unchanged:
# these are not -ffast-math.)
target_compile_options(skingraph_warnings INTERFACE -fno-math-errno -fno-trapping-math)
# GCC 12 at -O3 reports -Wrestrict inside libstdc++'s own std::string code
# (GCC bug 105329), not in ours: silence that one false positive.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
  target_compile_options(skingraph_warnings INTERFACE -Wno-restrict)
endif()

find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc flann)
find_package(OpenImageIO REQUIRED)
find_package(OpenEXR REQUIRED)  # IlmThread: its pool is shut down before exit (nodes/ProcessResources.h)
find_package(TBB REQUIRED)
find_package(ZLIB REQUIRED)  # nodes/io/PngEncoder.h
find_package(PkgConfig REQUIRED)
pkg_check_modules(libdeflate REQUIRED IMPORTED_TARGET libdeflate)  # nodes/io/ExrEncoder.h
find_package(nlohmann_json 3 REQUIRED)
find_package(glm REQUIRED)
find_package(assimp REQUIRED)

set(SKINGRAPH_SHARED_DATA "${CMAKE_SOURCE_DIR}/../shared/data" CACHE PATH
    "Real test data (DiLiGenT, head meshes); tests skip when it is absent")
set(SKINGRAPH_PRESET_DIR "${CMAKE_SOURCE_DIR}/presets")

add_subdirectory(graph_runtime)
add_subdirectory(preview)
add_subdirectory(nodes)
add_subdirectory(app)

include(cmake/Packaging.cmake)

if(SKINGRAPH_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(SKINGRAPH_BUILD_BENCH)
  add_subdirectory(bench)
endif()
if(SKINGRAPH_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
