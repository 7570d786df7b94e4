# Sources of src/nearfar/scene/pbrt: the pbrt-v4 importer (tokenizer, parameter lists, spectra,
# shapes, the scene loader in its stages), plus the scene converter and PLY writer used by `nearfar convert`,
# and the equal-area sphere mapping's test.
target_sources(nearfar_core PRIVATE
  ${CMAKE_CURRENT_LIST_DIR}/pbrt_tokenizer.cpp
  ${CMAKE_CURRENT_LIST_DIR}/pbrt_params.cpp
  ${CMAKE_CURRENT_LIST_DIR}/pbrt_spectrum.cpp
  ${CMAKE_CURRENT_LIST_DIR}/pbrt_shapes.cpp
  ${CMAKE_CURRENT_LIST_DIR}/pbrt_import_context.cpp
  ${CMAKE_CURRENT_LIST_DIR}/pbrt_directive_args.cpp
  ${CMAKE_CURRENT_LIST_DIR}/pbrt_transforms.cpp
  ${CMAKE_CURRENT_LIST_DIR}/pbrt_directives.cpp
  ${CMAKE_CURRENT_LIST_DIR}/pbrt_render_options.cpp
  ${CMAKE_CURRENT_LIST_DIR}/pbrt_spectrum_param.cpp
  ${CMAKE_CURRENT_LIST_DIR}/pbrt_lights.cpp
  ${CMAKE_CURRENT_LIST_DIR}/pbrt_textures.cpp
  ${CMAKE_CURRENT_LIST_DIR}/pbrt_materials.cpp
  ${CMAKE_CURRENT_LIST_DIR}/pbrt_assembly.cpp
  ${CMAKE_CURRENT_LIST_DIR}/pbrt_scene.cpp
  ${CMAKE_CURRENT_LIST_DIR}/ply_writer.cpp
  ${CMAKE_CURRENT_LIST_DIR}/../convert.cpp)
if(NEARFAR_BUILD_TESTS)
  target_sources(nearfar_tests PRIVATE
    ${CMAKE_CURRENT_LIST_DIR}/pbrt_test.cpp
    ${CMAKE_CURRENT_LIST_DIR}/pbrt_scenes_test.cpp
    ${CMAKE_CURRENT_LIST_DIR}/../../math/equal_area_test.cpp)
endif()
