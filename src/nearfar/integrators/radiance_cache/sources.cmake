target_sources(nearfar_core PRIVATE
  ${CMAKE_CURRENT_LIST_DIR}/settings.cpp
  ${CMAKE_CURRENT_LIST_DIR}/record_placement.cpp
  ${CMAKE_CURRENT_LIST_DIR}/far_field.cpp
  ${CMAKE_CURRENT_LIST_DIR}/far_gradient.cpp
  ${CMAKE_CURRENT_LIST_DIR}/ray_density.cpp
  ${CMAKE_CURRENT_LIST_DIR}/far_field_index.cpp
  ${CMAKE_CURRENT_LIST_DIR}/far_interpolation.cpp
  ${CMAKE_CURRENT_LIST_DIR}/near_field.cpp
  ${CMAKE_CURRENT_LIST_DIR}/near_visibility.cpp
  ${CMAKE_CURRENT_LIST_DIR}/near_hierarchy.cpp
  ${CMAKE_CURRENT_LIST_DIR}/debug_views.cpp
  ${CMAKE_CURRENT_LIST_DIR}/integrator.cpp
  ${CMAKE_CURRENT_LIST_DIR}/near_field_only.cpp
  ${CMAKE_CURRENT_LIST_DIR}/record_io.cpp
  ${CMAKE_CURRENT_LIST_DIR}/phases.cpp)
if(NEARFAR_BUILD_TESTS)
  target_sources(nearfar_tests PRIVATE
    ${CMAKE_CURRENT_LIST_DIR}/radiance_cache_test.cpp
    ${CMAKE_CURRENT_LIST_DIR}/record_io_test.cpp
    ${CMAKE_CURRENT_LIST_DIR}/near_visibility_test.cpp
    ${CMAKE_CURRENT_LIST_DIR}/near_field_test.cpp
    ${CMAKE_CURRENT_LIST_DIR}/near_hierarchy_test.cpp
    ${CMAKE_CURRENT_LIST_DIR}/far_field_test.cpp
    ${CMAKE_CURRENT_LIST_DIR}/far_interpolation_test.cpp
    ${CMAKE_CURRENT_LIST_DIR}/far_gradient_test.cpp
    ${CMAKE_CURRENT_LIST_DIR}/ray_density_test.cpp)
endif()
