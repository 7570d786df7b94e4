# Fuzz targets (targets/*.cpp, one loader entry point each; see docs/fuzzing.md).
#
# NEARFAR_BUILD_FUZZ=ON (clang, with NEARFAR_SANITIZE=address,undefined; bench/fuzz/run.sh
# configures it): every nearfar target is compiled with coverage instrumentation and each fuzz
# target links libFuzzer's main, nearfar_fuzz_<name>.
# Otherwise, with NEARFAR_BUILD_TESTS: each target links replay_main.cpp instead and a ctest test
# fuzz_replay_<name> runs it over corpus/<name> and regressions/<name> (seconds), so that a fixed
# finding that comes back fails the test suite.
set(NEARFAR_FUZZ_TARGETS json_scene pbrt_tokenizer pbrt_scene obj ply gltf pfm exr ldr set_params)

if(NEARFAR_BUILD_FUZZ)
  # Instrument the library (it links nearfar_warnings privately) as well as the targets.
  target_compile_options(nearfar_warnings INTERFACE -fsanitize=fuzzer-no-link)
endif()

add_library(nearfar_fuzz_support STATIC fuzz_support.cpp)
target_link_libraries(nearfar_fuzz_support PUBLIC nearfar_core PRIVATE nearfar_warnings)
target_include_directories(nearfar_fuzz_support PUBLIC ${PROJECT_SOURCE_DIR})
target_compile_definitions(nearfar_fuzz_support PRIVATE
  NEARFAR_FUZZ_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data")
if(NOT NEARFAR_BUILD_FUZZ)
  add_library(nearfar_fuzz_replay_main STATIC replay_main.cpp)
  target_link_libraries(nearfar_fuzz_replay_main PRIVATE nearfar_fuzz_support nearfar_warnings)
endif()

foreach(name IN LISTS NEARFAR_FUZZ_TARGETS)
  add_executable(nearfar_fuzz_${name} targets/${name}.cpp)
  target_link_libraries(nearfar_fuzz_${name} PRIVATE nearfar_fuzz_support nearfar_warnings)
  if(NEARFAR_BUILD_FUZZ)
    target_link_options(nearfar_fuzz_${name} PRIVATE -fsanitize=fuzzer)
  else()
    target_link_libraries(nearfar_fuzz_${name} PRIVATE nearfar_fuzz_replay_main)
    add_test(NAME fuzz_replay_${name}
      COMMAND nearfar_fuzz_${name} ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name}
              ${CMAKE_CURRENT_SOURCE_DIR}/regressions/${name})
  endif()
endforeach()
