# Sources of src/nearfar/image.
target_sources(nearfar_core PRIVATE
  ${CMAKE_CURRENT_LIST_DIR}/exr_io.cpp
  ${CMAKE_CURRENT_LIST_DIR}/image_io.cpp
  ${CMAKE_CURRENT_LIST_DIR}/jpeg_check.cpp
  ${CMAKE_CURRENT_LIST_DIR}/ldr_io.cpp
  ${CMAKE_CURRENT_LIST_DIR}/pfm_io.cpp
  ${CMAKE_CURRENT_LIST_DIR}/stb_impl.cpp
  ${CMAKE_CURRENT_LIST_DIR}/image_writing.cpp)
if(NEARFAR_BUILD_TESTS)
  target_sources(nearfar_tests PRIVATE
    ${CMAKE_CURRENT_LIST_DIR}/image_test.cpp
    ${CMAKE_CURRENT_LIST_DIR}/jpeg_check_test.cpp)
endif()
if(NEARFAR_BUILD_TESTS)
  # image_test.cpp reads individual EXR layers back with OpenEXR directly.
  target_link_libraries(nearfar_tests PRIVATE OpenEXR::OpenEXR)
endif()
