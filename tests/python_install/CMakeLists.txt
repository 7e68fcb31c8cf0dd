# python_install.pip: `pip install .` of this source tree (pyproject.toml, scikit-build-core)
# into a fresh venv, then python/tests against the installed package. Skipped where
# ${GRAN_PYTHON} has no scikit-build-core (Debian 12). The wheel build compiles gran::formats,
# gran::analysis and _gran again: several minutes, all cores (RUN_SERIAL).
if(NOT GRAN_BUILD_PYTHON)
  return()
endif()
add_test(NAME python_install.pip
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/pip_install.sh ${PROJECT_SOURCE_DIR})
set_tests_properties(python_install.pip PROPERTIES
  ENVIRONMENT "GRAN_PYTHON=${GRAN_PYTHON};GRAN_BIN=${PROJECT_BINARY_DIR}/bin;GRAN_FORMATS_FIXTURES=${PROJECT_BINARY_DIR}/tests/formats/fixtures;GRAN_TEST_TMP=${CMAKE_CURRENT_BINARY_DIR}/test-tmp"
  FIXTURES_REQUIRED formats_fixtures
  SKIP_RETURN_CODE 77
  RUN_SERIAL TRUE
  TIMEOUT 3600)
