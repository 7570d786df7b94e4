target_sources(nearfar_core PRIVATE
  ${CMAKE_CURRENT_LIST_DIR}/render_loop.cpp
  ${CMAKE_CURRENT_LIST_DIR}/render_region.cpp
  ${CMAKE_CURRENT_LIST_DIR}/render_job.cpp
  ${CMAKE_CURRENT_LIST_DIR}/output.cpp)
if(NEARFAR_BUILD_TESTS)
  target_sources(nearfar_tests PRIVATE
    ${CMAKE_CURRENT_LIST_DIR}/render_job_test.cpp
    ${CMAKE_CURRENT_LIST_DIR}/render_guard_test.cpp)
endif()
