# The Python package `gran`: the extension module _gran (pybind11, thin bindings over
# gran::formats and gran::analysis) and the pure-Python gran/*.py next to it. The build tree
# holds an importable package in <build>/python (PYTHONPATH=<build>/python).

if(NOT GRAN_BUILD_PYTHON)
  return()
endif()

if(SKBUILD)
  # `pip install .` (pyproject.toml, scikit-build-core): build for the interpreter pip runs,
  # which scikit-build-core passes as Python3_EXECUTABLE, and install into the wheel's platlib.
  find_package(Python3 REQUIRED COMPONENTS Interpreter Development.Module)
  set(GRAN_PYTHON_INSTALL_DIR ${SKBUILD_PLATLIB_DIR})
else()
  set(Python3_EXECUTABLE ${GRAN_PYTHON})
  find_package(Python3 REQUIRED COMPONENTS Interpreter Development.Module)
  set(GRAN_PYTHON_INSTALL_DIR ${Python3_SITEARCH} CACHE PATH
    "Where cmake --install puts the gran package (default: the site directory of ${GRAN_PYTHON})")
endif()
find_package(pybind11 CONFIG REQUIRED)

# The static libraries go into a shared module.
set_target_properties(gran_formats gran_analysis PROPERTIES POSITION_INDEPENDENT_CODE ON)

pybind11_add_module(_gran
  src/module.cpp
  src/numpy_views.cpp
  src/trajectory_bindings.cpp
  src/correlation_bindings.cpp
  src/flow_field_bindings.cpp
  src/structure_factor_bindings.cpp
  src/current_correlation_bindings.cpp
  src/result_table_bindings.cpp
  src/trajectory_writer_bindings.cpp
)
target_link_libraries(_gran PRIVATE gran::analysis gran::warnings gran::tuning)
set_target_properties(_gran PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/gran)

set(GRAN_PYTHON_SOURCES gran/__init__.py gran/_gsd.py gran/_progress.py gran/_tables.py
  gran/convert.py gran/mda.py)
file(MAKE_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/gran)
foreach(source IN LISTS GRAN_PYTHON_SOURCES)
  file(CREATE_LINK ${CMAKE_CURRENT_SOURCE_DIR}/${source} ${CMAKE_CURRENT_BINARY_DIR}/${source}
    SYMBOLIC)
endforeach()

# Component python: the wheel installs only these (pyproject.toml, install.components).
install(TARGETS _gran LIBRARY DESTINATION ${GRAN_PYTHON_INSTALL_DIR}/gran COMPONENT python)
install(FILES ${GRAN_PYTHON_SOURCES} DESTINATION ${GRAN_PYTHON_INSTALL_DIR}/gran
  COMPONENT python)

# gran-convert (gran/convert.py): a link in <build>/bin, as for gran-plot, and the program in
# the install tree (it imports the installed package).
file(CREATE_LINK ${CMAKE_CURRENT_SOURCE_DIR}/gran-convert ${PROJECT_BINARY_DIR}/bin/gran-convert
  SYMBOLIC)
install(PROGRAMS gran-convert DESTINATION bin)

if(GRAN_BUILD_TESTS)
  add_test(NAME python.pytest
    COMMAND ${GRAN_PYTHON} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/tests)
  set_tests_properties(python.pytest PROPERTIES
    ENVIRONMENT "PYTHONPATH=${CMAKE_CURRENT_BINARY_DIR};GRAN_BIN=${PROJECT_BINARY_DIR}/bin;GRAN_FORMATS_FIXTURES=${PROJECT_BINARY_DIR}/tests/formats/fixtures;GRAN_TEST_TMP=${CMAKE_CURRENT_BINARY_DIR}/test-tmp"
    FIXTURES_REQUIRED formats_fixtures
    TIMEOUT 600)
endif()
