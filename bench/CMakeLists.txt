# Benchmarks: ray throughput of the path tracer against bare Embree, mesh loading / BVH build, and
# the irradiance cache's settings against a converged gather. Built when NEARFAR_BUILD_BENCH=ON;
# run the first two with bench/run_ray_bench.sh. Each takes --help.
find_package(CLI11 REQUIRED)
find_package(LibLZMA REQUIRED)

add_executable(nearfar_bench_rays ray_throughput.cpp)
target_link_libraries(nearfar_bench_rays PRIVATE nearfar_core nearfar_warnings embree TBB::tbb
  CLI11::CLI11)

add_executable(nearfar_bench_load mesh_load.cpp)
target_link_libraries(nearfar_bench_load PRIVATE nearfar_core nearfar_warnings embree TBB::tbb
  LibLZMA::LibLZMA CLI11::CLI11)

# Builds its scenes with the test helpers (tests/render_helpers.h, header only) and reads
# data/default/scene.json from the source tree.
add_executable(nearfar_bench_irradiance_cache irradiance_cache.cpp)
target_link_libraries(nearfar_bench_irradiance_cache PRIVATE nearfar_core nearfar_warnings
  CLI11::CLI11)
target_include_directories(nearfar_bench_irradiance_cache PRIVATE ${PROJECT_SOURCE_DIR})
target_compile_definitions(nearfar_bench_irradiance_cache PRIVATE
  NEARFAR_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
