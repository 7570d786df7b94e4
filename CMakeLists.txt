# nearfar: a CPU renderer for diffuse global illumination (irradiance decomposition final gather).
cmake_minimum_required(VERSION 3.24)
project(nearfar VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)  # the static core is linked into the Python module too
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(NEARFAR_BUILD_APPS "Build the nearfar command-line tool" ON)
option(NEARFAR_BUILD_TESTS "Build the C++ unit tests" ON)
option(NEARFAR_BUILD_PYTHON "Build the Python module (needs nanobind)" ON)
option(NEARFAR_BUILD_BENCH "Build the benchmark programs" ON)
option(NEARFAR_BUILD_FUZZ "Build the libFuzzer targets (clang; see docs/fuzzing.md)" OFF)
set(NEARFAR_SANITIZE "" CACHE STRING "Sanitizers to enable, e.g. address,undefined")

find_package(embree 3 REQUIRED)
find_package(TBB REQUIRED)
find_package(OpenEXR REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(tinyobjloader REQUIRED)
find_package(LibLZMA REQUIRED)
find_package(Threads REQUIRED)

include(cmake/warnings.cmake)

# The core library: every layer below src/nearfar, one sources.cmake per folder.
add_library(nearfar_core STATIC)
target_include_directories(nearfar_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_include_directories(nearfar_core SYSTEM PRIVATE /usr/include/stb)
target_link_libraries(nearfar_core
  PUBLIC TBB::tbb nlohmann_json::nlohmann_json Threads::Threads
  PRIVATE nearfar_warnings embree OpenEXR::OpenEXR tinyobjloader::tinyobjloader LibLZMA::LibLZMA)

if(NEARFAR_BUILD_TESTS)
  find_package(GTest REQUIRED)
  add_executable(nearfar_tests)
  target_link_libraries(nearfar_tests PRIVATE nearfar_core nearfar_warnings GTest::gtest_main)
  target_include_directories(nearfar_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(nearfar_tests PRIVATE
    NEARFAR_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
endif()

include(src/nearfar/util/sources.cmake)
include(src/nearfar/math/sources.cmake)
include(src/nearfar/image/sources.cmake)
include(src/nearfar/scene/sources.cmake)
include(src/nearfar/scene/loaders/sources.cmake)
include(src/nearfar/scene/pbrt/sources.cmake)
include(src/nearfar/scene/gltf/sources.cmake)
include(src/nearfar/accel/sources.cmake)
include(src/nearfar/gi/sources.cmake)
include(src/nearfar/render/sources.cmake)
include(src/nearfar/integrators/sources.cmake)
include(src/nearfar/integrators/irradiance_cache/sources.cmake)
include(src/nearfar/integrators/radiance_cache/sources.cmake)

if(NEARFAR_BUILD_TESTS)
  enable_testing()
  include(GoogleTest)
  gtest_discover_tests(nearfar_tests DISCOVERY_TIMEOUT 60)
endif()

# The fuzz targets: libFuzzer programs with NEARFAR_BUILD_FUZZ, else their corpus replay tests.
if(NEARFAR_BUILD_FUZZ OR NEARFAR_BUILD_TESTS)
  add_subdirectory(tests/fuzz)
endif()
if(NEARFAR_BUILD_APPS)
  add_subdirectory(apps)
endif()
if(NEARFAR_BUILD_BENCH)
  add_subdirectory(bench)
endif()
if(NEARFAR_BUILD_PYTHON)
  add_subdirectory(python)
endif()
