target_sources(nearfar_core PRIVATE
  ${CMAKE_CURRENT_LIST_DIR}/distribution.cpp
  ${CMAKE_CURRENT_LIST_DIR}/form_factor.cpp
  ${CMAKE_CURRENT_LIST_DIR}/transform.cpp)
if(NEARFAR_BUILD_TESTS)
  target_sources(nearfar_tests PRIVATE
    ${CMAKE_CURRENT_LIST_DIR}/distribution_test.cpp
    ${CMAKE_CURRENT_LIST_DIR}/fast_atan_test.cpp
    ${CMAKE_CURRENT_LIST_DIR}/form_factor_test.cpp
    ${CMAKE_CURRENT_LIST_DIR}/frame_test.cpp
    ${CMAKE_CURRENT_LIST_DIR}/rng_test.cpp
    ${CMAKE_CURRENT_LIST_DIR}/sampling_test.cpp
    ${CMAKE_CURRENT_LIST_DIR}/sh_test.cpp
    ${CMAKE_CURRENT_LIST_DIR}/sobol_test.cpp
    ${CMAKE_CURRENT_LIST_DIR}/transform_test.cpp)
endif()
