# The command-line front ends as a user meets them: misspelt options and config keys, missing
# input files, exit codes, the same for gran-sim, every gran-analyze subcommand and gran-plot.
add_test(NAME cli.messages
  COMMAND ${GRAN_PYTHON} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/test_cli_messages.py)
set_tests_properties(cli.messages PROPERTIES
  ENVIRONMENT "GRAN_BIN=${PROJECT_BINARY_DIR}/bin;GRAN_PLOT=${PROJECT_SOURCE_DIR}/analysis/plot/gran-plot;GRAN_TEST_TMP=${CMAKE_CURRENT_BINARY_DIR}/tmp"
  TIMEOUT 300)

# Every option named in a --help, README.md or docs/*.md exists for the command it is
# attributed to (third-party tools' options against their own help); commands are found from
# the help texts.
add_test(NAME docs.options
  COMMAND ${GRAN_PYTHON} -m pytest -q -p no:cacheprovider
    ${CMAKE_CURRENT_SOURCE_DIR}/test_documented_options.py)
set_tests_properties(docs.options PROPERTIES
  ENVIRONMENT "GRAN_BIN=${PROJECT_BINARY_DIR}/bin;GRAN_SOURCE=${PROJECT_SOURCE_DIR}"
  TIMEOUT 300)

# --progress / --quiet of gran-sim and gran-analyze (results unchanged), gran-sim --estimate.
add_test(NAME cli.progress
  COMMAND ${GRAN_PYTHON} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/test_progress.py)
set_tests_properties(cli.progress PROPERTIES
  ENVIRONMENT "GRAN_BIN=${PROJECT_BINARY_DIR}/bin;GRAN_TEST_TMP=${CMAKE_CURRENT_BINARY_DIR}/tmp"
  TIMEOUT 300)

# --threads gives the same bits for 1, 2 and 3 threads; --partial parts merged by
# gran-analyze merge equal one run over all their frames; merge refuses mismatched parts.
add_test(NAME cli.threads_merge
  COMMAND ${GRAN_PYTHON} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/test_threads_merge.py)
set_tests_properties(cli.threads_merge PROPERTIES
  ENVIRONMENT "GRAN_BIN=${PROJECT_BINARY_DIR}/bin;GRAN_TEST_TMP=${CMAKE_CURRENT_BINARY_DIR}/tmp"
  TIMEOUT 600)

# Accelerated runs stored before --redraw-probability (P = 1): one --ensemble state with a new
# P = 1 run, and --resume continues them bit for bit.
add_test(NAME cli.redraw_probability
  COMMAND ${GRAN_PYTHON} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/test_redraw_probability.py)
set_tests_properties(cli.redraw_probability PROPERTIES
  ENVIRONMENT "GRAN_BIN=${PROJECT_BINARY_DIR}/bin;GRAN_TEST_TMP=${CMAKE_CURRENT_BINARY_DIR}/tmp"
  TIMEOUT 300)
