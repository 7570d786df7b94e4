# Integrator `irradiance_cache` (method.md, section 4) and its records view.
target_sources(nearfar_core PRIVATE
  ${CMAKE_CURRENT_LIST_DIR}/record_octree.cpp
  ${CMAKE_CURRENT_LIST_DIR}/gradient_gather.cpp
  ${CMAKE_CURRENT_LIST_DIR}/cache.cpp
  ${CMAKE_CURRENT_LIST_DIR}/integrator.cpp
  ${CMAKE_CURRENT_LIST_DIR}/record_io.cpp
  ${CMAKE_CURRENT_LIST_DIR}/phases.cpp)
if(NEARFAR_BUILD_TESTS)
  target_sources(nearfar_tests PRIVATE
    ${CMAKE_CURRENT_LIST_DIR}/record_io_test.cpp
    ${CMAKE_CURRENT_LIST_DIR}/irradiance_cache_test.cpp)
endif()
