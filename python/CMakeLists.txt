# The Python package `nearfar`: the nanobind extension `nearfar._nearfar` (a thin translation
# layer over nearfar_core) plus the pure-Python files in python/nearfar/.
#
# The build tree is an importable package: the module and the .py files land together in
# ${CMAKE_CURRENT_BINARY_DIR}/nearfar, so `PYTHONPATH=<build>/python python -c "import nearfar"`
# works. `pip install .` (scikit-build-core, see pyproject.toml) uses the install() rules below.

find_package(Python 3.9 COMPONENTS Interpreter Development.Module REQUIRED)

execute_process(
  COMMAND "${Python_EXECUTABLE}" -m nanobind --cmake_dir
  OUTPUT_VARIABLE nanobind_ROOT
  OUTPUT_STRIP_TRAILING_WHITESPACE
  RESULT_VARIABLE nearfar_nanobind_result)
if(NOT nearfar_nanobind_result EQUAL 0)
  message(FATAL_ERROR "nanobind not found for ${Python_EXECUTABLE}; install it with "
                      "'${Python_EXECUTABLE} -m pip install nanobind' (or configure with "
                      "-DNEARFAR_BUILD_PYTHON=OFF)")
endif()
find_package(nanobind CONFIG REQUIRED)

set(NEARFAR_PYTHON_PACKAGE_DIR ${CMAKE_CURRENT_BINARY_DIR}/nearfar)

nanobind_add_module(_nearfar NB_STATIC
  src/module.cpp
  src/convert.cpp
  src/scene.cpp
  src/render.cpp
  src/image.cpp
  src/distributed.cpp)
target_link_libraries(_nearfar PRIVATE nearfar_core nearfar_warnings)
# Our warnings apply to our code, not to nanobind's headers (a directory given both with -I and
# -isystem is searched as a system directory).
execute_process(
  COMMAND "${Python_EXECUTABLE}" -m nanobind --include_dir
  OUTPUT_VARIABLE nearfar_nanobind_include_dir
  OUTPUT_STRIP_TRAILING_WHITESPACE)
target_include_directories(_nearfar SYSTEM PRIVATE ${nearfar_nanobind_include_dir})
target_compile_definitions(_nearfar PRIVATE NEARFAR_VERSION="${PROJECT_VERSION}")
set_target_properties(_nearfar PROPERTIES
  LIBRARY_OUTPUT_DIRECTORY ${NEARFAR_PYTHON_PACKAGE_DIR})

# The pure-Python part of the package, copied next to the module whenever it changes.
set(NEARFAR_PYTHON_FILES
    nearfar/__init__.py nearfar/__main__.py nearfar/compare.py nearfar/report.py nearfar/jsonc.py
    nearfar/render_defaults.py
    nearfar/bench/__init__.py nearfar/bench/analysis.py nearfar/bench/denoise.py nearfar/bench/errors.py
    nearfar/bench/formatting.py nearfar/bench/gather_references.py
    nearfar/bench/records.py nearfar/bench/references.py nearfar/bench/renders.py
    nearfar/bench/report_scenes.py nearfar/bench/results_files.py nearfar/bench/runs.py
    nearfar/bench/scenes.py nearfar/bench/spec.py
    nearfar/cli/__init__.py nearfar/cli/bench.py nearfar/cli/compare.py nearfar/cli/report.py
    nearfar/cli/render.py nearfar/cli/info.py nearfar/cli/convert.py nearfar/extras.py
    nearfar/distributed/__init__.py nearfar/distributed/bundle.py nearfar/distributed/graph.py
    nearfar/distributed/stats.py nearfar/distributed/tasks.py)
set(NEARFAR_PYTHON_ASSETS nearfar/report_assets/report.js nearfar/report_assets/report.css)
set(nearfar_python_outputs "")
foreach(file IN LISTS NEARFAR_PYTHON_FILES NEARFAR_PYTHON_ASSETS)
  set(out ${CMAKE_CURRENT_BINARY_DIR}/${file})
  add_custom_command(
    OUTPUT ${out}
    COMMAND ${CMAKE_COMMAND} -E copy_if_different ${CMAKE_CURRENT_SOURCE_DIR}/${file} ${out}
    DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${file}
    COMMENT "Copying python/${file}")
  list(APPEND nearfar_python_outputs ${out})
endforeach()
add_custom_target(nearfar_python_files ALL DEPENDS ${nearfar_python_outputs})
add_dependencies(_nearfar nearfar_python_files)

# Wheel layout (scikit-build-core installs into the wheel's platlib root).
install(TARGETS _nearfar LIBRARY DESTINATION nearfar COMPONENT python)
foreach(file IN LISTS NEARFAR_PYTHON_FILES)
  get_filename_component(package_dir ${file} DIRECTORY)
  install(FILES ${file} DESTINATION ${package_dir} COMPONENT python)
endforeach()
install(FILES ${NEARFAR_PYTHON_ASSETS} DESTINATION nearfar/report_assets COMPONENT python)
