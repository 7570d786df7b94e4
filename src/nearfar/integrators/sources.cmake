target_sources(nearfar_core PRIVATE
  ${CMAKE_CURRENT_LIST_DIR}/path.cpp
  ${CMAKE_CURRENT_LIST_DIR}/first_hit_shading.cpp
  ${CMAKE_CURRENT_LIST_DIR}/final_gather.cpp
  ${CMAKE_CURRENT_LIST_DIR}/gather.cpp
  ${CMAKE_CURRENT_LIST_DIR}/memory_estimate.cpp
  ${CMAKE_CURRENT_LIST_DIR}/photon_view.cpp
  ${CMAKE_CURRENT_LIST_DIR}/registry.cpp)
if(NEARFAR_BUILD_TESTS)
  target_sources(nearfar_tests PRIVATE
    ${CMAKE_CURRENT_LIST_DIR}/analytic_scenes_test.cpp
    ${CMAKE_CURRENT_LIST_DIR}/first_hit_shading_test.cpp)
endif()
