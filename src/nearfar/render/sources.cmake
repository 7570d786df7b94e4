target_sources(nearfar_core PRIVATE
  ${CMAKE_CURRENT_LIST_DIR}/render_loop.cpp
  ${CMAKE_CURRENT_LIST_DIR}/output.cpp)
