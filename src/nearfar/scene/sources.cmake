target_sources(nearfar_core PRIVATE
  ${CMAKE_CURRENT_LIST_DIR}/json_scene.cpp
  ${CMAKE_CURRENT_LIST_DIR}/import_diagnostics.cpp
  ${CMAKE_CURRENT_LIST_DIR}/procedural_shapes.cpp
  ${CMAKE_CURRENT_LIST_DIR}/texture.cpp
  ${CMAKE_CURRENT_LIST_DIR}/camera.cpp
  ${CMAKE_CURRENT_LIST_DIR}/pixel_filter.cpp
  ${CMAKE_CURRENT_LIST_DIR}/image_sampling.cpp
  ${CMAKE_CURRENT_LIST_DIR}/lights.cpp
  ${CMAKE_CURRENT_LIST_DIR}/scene.cpp
  ${CMAKE_CURRENT_LIST_DIR}/value_bounds.cpp)
if(NEARFAR_BUILD_TESTS)
  target_sources(nearfar_tests PRIVATE
    ${CMAKE_CURRENT_LIST_DIR}/json_scene_test.cpp
    ${CMAKE_CURRENT_LIST_DIR}/pixel_filter_test.cpp
    ${CMAKE_CURRENT_LIST_DIR}/scene_hit_test.cpp
    ${CMAKE_CURRENT_LIST_DIR}/value_bounds_test.cpp)
endif()
