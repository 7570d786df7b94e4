# Sources of src/nearfar/scene/loaders: mesh files (OBJ via tinyobjloader, PLY) and validation.
target_sources(nearfar_core PRIVATE
  ${CMAKE_CURRENT_LIST_DIR}/mesh_loader.cpp
  ${CMAKE_CURRENT_LIST_DIR}/mesh_validate.cpp
  ${CMAKE_CURRENT_LIST_DIR}/obj_check.cpp
  ${CMAKE_CURRENT_LIST_DIR}/obj_loader.cpp
  ${CMAKE_CURRENT_LIST_DIR}/ply_header.cpp
  ${CMAKE_CURRENT_LIST_DIR}/ply_loader.cpp)
if(NEARFAR_BUILD_TESTS)
  target_sources(nearfar_tests PRIVATE
    ${CMAKE_CURRENT_LIST_DIR}/mesh_loader_test.cpp
    ${CMAKE_CURRENT_LIST_DIR}/mesh_validate_test.cpp)
endif()
