# The Python module (pybind11, Debian pybind11-dev): built into
# build/python/mesoscan/ beside its pure-Python part, importable with
# PYTHONPATH=build/python.
set(PYBIND11_FINDPYTHON ON)
find_package(pybind11 CONFIG REQUIRED)
pybind11_add_module(_mesoscan module.cc bind_options.cc bind_scene.cc
  bind_recovery.cc bind_acquisition.cc)
target_include_directories(_mesoscan PRIVATE ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(_mesoscan PRIVATE mesoscan_acquisition
  mesoscan_interop mesoscan_calibration mesoscan_evaluation mesoscan_surface
  mesoscan_recovery mesoscan_simulation mesoscan_illumination
  mesoscan_geometry mesoscan_io mesoscan_util)
set(package_dir ${PROJECT_BINARY_DIR}/python/mesoscan)
set_target_properties(_mesoscan PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${package_dir})
foreach(f __init__.py __init__.pyi py.typed)
  configure_file(${PROJECT_SOURCE_DIR}/python/mesoscan/${f} ${package_dir}/${f} COPYONLY)
endforeach()
install(DIRECTORY ${package_dir}
  DESTINATION lib/python3/dist-packages
  PATTERN "__pycache__" EXCLUDE)

if(MESOSCAN_BUILD_TESTS)
  add_test(NAME python.pytest
    COMMAND ${Python_EXECUTABLE} -m pytest -q -p no:cacheprovider
            ${PROJECT_SOURCE_DIR}/python/tests)
  set_tests_properties(python.pytest PROPERTIES
    ENVIRONMENT "PYTHONPATH=${PROJECT_BINARY_DIR}/python;MESOSCAN_EXAMPLES=${PROJECT_SOURCE_DIR}/examples;MESOSCAN_SHARED_DATA=${PROJECT_SOURCE_DIR}/../shared/data;MESOSCAN_BUILD_DIR=${PROJECT_BINARY_DIR};CMAKE_COMMAND=${CMAKE_COMMAND}"
    TIMEOUT 600)
endif()
