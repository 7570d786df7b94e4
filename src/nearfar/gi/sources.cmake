target_sources(nearfar_core PRIVATE
  ${CMAKE_CURRENT_LIST_DIR}/direct_light.cpp
  ${CMAKE_CURRENT_LIST_DIR}/path_tracer.cpp
  ${CMAKE_CURRENT_LIST_DIR}/photon_atlas.cpp
  ${CMAKE_CURRENT_LIST_DIR}/photon_map.cpp
  ${CMAKE_CURRENT_LIST_DIR}/surface_area_samples.cpp
  ${CMAKE_CURRENT_LIST_DIR}/secondary_sources.cpp)
if(NEARFAR_BUILD_TESTS)
  target_sources(nearfar_tests PRIVATE
    ${CMAKE_CURRENT_LIST_DIR}/photon_atlas_test.cpp
    ${CMAKE_CURRENT_LIST_DIR}/photon_map_test.cpp
    ${CMAKE_CURRENT_LIST_DIR}/surface_area_samples_test.cpp)
endif()
