include(GoogleTest)

# Python checks (MDAnalysis, h5py) run with ${GRAN_PYTHON}, set at the top level.

add_subdirectory(formats)
add_subdirectory(sim)
add_subdirectory(analysis)
add_subdirectory(hostile)

# Issue 8: the quick version of the paper's study, end to end (gran-sim -> gran-analyze ->
# gran-plot -> report.md). gran-paper exits non-zero if a run or an analysis fails or if the
# report's sanity checks fail: G below the elastic value in every box, <v1par v2par> positive
# at contact, the white-noise flow-field ratio at least 5x the elastic one.
add_test(NAME paper.quick
  COMMAND ${GRAN_PYTHON} ${PROJECT_SOURCE_DIR}/analysis/pipeline/gran-paper --quick
    --bin ${PROJECT_BINARY_DIR}/bin --out ${CMAKE_CURRENT_BINARY_DIR}/paper-quick)
set_tests_properties(paper.quick PROPERTIES TIMEOUT 1500 RUN_SERIAL TRUE)
