# Tests of gran::analysis.

add_executable(test_flow_field test_flow_field.cpp)
target_link_libraries(test_flow_field PRIVATE gran::analysis GTest::gtest_main gran::warnings gran::tuning)
gtest_discover_tests(test_flow_field)

add_executable(test_snapshot test_snapshot.cpp)
target_link_libraries(test_snapshot PRIVATE gran::analysis PkgConfig::CAIRO GTest::gtest_main
  gran::warnings gran::tuning)
set(fontconfig_lsan "LSAN_OPTIONS=suppressions=${CMAKE_CURRENT_SOURCE_DIR}/lsan_fontconfig.supp")
gtest_discover_tests(test_snapshot PROPERTIES ENVIRONMENT "${fontconfig_lsan}")

add_executable(test_vortex_run test_vortex_run.cpp)
target_link_libraries(test_vortex_run PRIVATE gran::analysis GTest::gtest_main gran::warnings
  gran::tuning)
gtest_discover_tests(test_vortex_run DISCOVERY_TIMEOUT 30)

# vortex and snapshot through the command line, the result schema and the figure, on a small
# synthetic trajectory (random divergence-free flow plus noise; write_vortex_trajectory.cpp).
add_executable(write_vortex_trajectory write_vortex_trajectory.cpp)
target_link_libraries(write_vortex_trajectory PRIVATE gran::formats gran::warnings gran::tuning)
set(vortex_smoke ${CMAKE_CURRENT_BINARY_DIR}/vortex_smoke)
add_test(NAME vortex_smoke_trajectory
  COMMAND $<TARGET_FILE:write_vortex_trajectory> ${vortex_smoke}/flow.h5 1500 50 12)
set_tests_properties(vortex_smoke_trajectory PROPERTIES FIXTURES_SETUP vortex_smoke_file)
add_test(NAME vortex_smoke_analyze
  COMMAND $<TARGET_FILE:gran-analyze> vortex ${vortex_smoke}/flow.h5 --extent 8 --bin 0.5
    --lag 0 1 -o ${vortex_smoke}/vortex.h5)
# The summary must report the origin speed and the ratio.
set_tests_properties(vortex_smoke_analyze PROPERTIES FIXTURES_REQUIRED vortex_smoke_file
  FIXTURES_SETUP vortex_smoke_result
  PASS_REGULAR_EXPRESSION "origin speed [0-9.]+ \\+- [0-9.e-]+ v0, longest off-origin vector .* ratio [0-9.]+")
add_test(NAME vortex_smoke_csv
  COMMAND $<TARGET_FILE:gran-analyze> vortex ${vortex_smoke}/flow.h5 --extent 5 -o
    ${vortex_smoke}/vortex.csv)
set_tests_properties(vortex_smoke_csv PROPERTIES FIXTURES_REQUIRED vortex_smoke_file)
add_test(NAME vortex_result_schema
  COMMAND ${GRAN_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/check_vortex_schema.py
    ${PROJECT_SOURCE_DIR}/data-schema/results/vortex.tsv ${vortex_smoke}/vortex.h5 1 2)
set_tests_properties(vortex_result_schema PROPERTIES FIXTURES_REQUIRED vortex_smoke_result
  PASS_REGULAR_EXPRESSION " 0 problems against ")
# The figure (quiver panels, close-up, vorticity underlay): must exist and exceed 20 kB.
add_test(NAME vortex_plot_smoke
  COMMAND ${GRAN_PYTHON} -c
    "import subprocess, os, sys; d = sys.argv[1]; out = os.path.join(d, 'vortex.png'); subprocess.run([sys.argv[2], 'vortex', os.path.join(d, 'vortex.h5'), os.path.join(d, 'vortex.h5'), '--labels', 'lag 0', 'copy', '--closeup', '0', '4', '0', '4', '--background', 'vorticity', '-o', out], check=True); sys.exit(0 if os.path.getsize(out) > 20000 else 1)"
    ${vortex_smoke} ${PROJECT_SOURCE_DIR}/analysis/plot/gran-plot)
set_tests_properties(vortex_plot_smoke PROPERTIES FIXTURES_REQUIRED vortex_smoke_result)
add_test(NAME snapshot_smoke
  COMMAND $<TARGET_FILE:gran-analyze> snapshot ${vortex_smoke}/flow.h5 --frame 3 --color speed
    -o ${vortex_smoke}/snapshot.svg)
set_tests_properties(snapshot_smoke PROPERTIES FIXTURES_REQUIRED vortex_smoke_file
  PASS_REGULAR_EXPRESSION "frame 3 .*snapshot.svg" ENVIRONMENT "${fontconfig_lsan}")
# Exit codes: bad data 3, bad usage 2, each with a message naming the problem.
add_test(NAME vortex_cli_missing_file
  COMMAND sh -c "$<TARGET_FILE:gran-analyze> vortex ${vortex_smoke}/none.h5 -o ${vortex_smoke}/x.h5; test $? -eq 3")
add_test(NAME vortex_cli_bad_extent
  COMMAND sh -c "$<TARGET_FILE:gran-analyze> vortex ${vortex_smoke}/flow.h5 --extent 30 -o ${vortex_smoke}/x.h5 2>&1; test $? -eq 2")
set_tests_properties(vortex_cli_bad_extent PROPERTIES FIXTURES_REQUIRED vortex_smoke_file
  PASS_REGULAR_EXPRESSION "flow.h5: --extent 30")
add_test(NAME snapshot_cli_bad_frame
  COMMAND sh -c "$<TARGET_FILE:gran-analyze> snapshot ${vortex_smoke}/flow.h5 --frame 99 -o ${vortex_smoke}/x.png 2>&1; test $? -eq 2")
set_tests_properties(snapshot_cli_bad_frame PROPERTIES FIXTURES_REQUIRED vortex_smoke_file
  PASS_REGULAR_EXPRESSION "flow.h5: --frame 99")

# End to end with the real simulator (paper Fig. 4): white noise at T ~ 1.05 against elastic
# disks, nu = 0.5, N = 1762, 40 frames each (a few seconds). Thresholds and their reasons are in
# check_vortex_e2e.py.
if(TARGET gran-sim)
  set(vortex_e2e ${CMAKE_CURRENT_BINARY_DIR}/vortex_e2e)
  add_test(NAME vortex_e2e_directory COMMAND ${CMAKE_COMMAND} -E make_directory ${vortex_e2e})
  set_tests_properties(vortex_e2e_directory PROPERTIES FIXTURES_SETUP vortex_e2e_directory)
  add_test(NAME vortex_e2e_white_noise
    COMMAND $<TARGET_FILE:gran-sim> --particles 1762 --packing 0.5 --restitution paper
      --forcing white-noise --kick 0.63 --initial-temperature 1.05 --equilibrate 200
      --frames 40 --frame-interval 0.7 --seed 7 --quiet -o ${vortex_e2e}/white_noise.h5)
  add_test(NAME vortex_e2e_elastic
    COMMAND $<TARGET_FILE:gran-sim> --particles 1762 --packing 0.5 --restitution elastic
      --forcing none --initial-temperature 1.05 --equilibrate 100 --frames 40
      --frame-interval 0.7 --seed 7 --quiet -o ${vortex_e2e}/elastic.h5)
  set_tests_properties(vortex_e2e_white_noise vortex_e2e_elastic PROPERTIES
    FIXTURES_REQUIRED vortex_e2e_directory FIXTURES_SETUP vortex_e2e_runs TIMEOUT 120)
  add_test(NAME vortex_e2e_analyze
    COMMAND $<TARGET_FILE:gran-analyze> vortex ${vortex_e2e}/white_noise.h5
      ${vortex_e2e}/elastic.h5 --lag 0 0.7 -o ${vortex_e2e}/vortex.h5)
  set_tests_properties(vortex_e2e_analyze PROPERTIES FIXTURES_REQUIRED vortex_e2e_runs
    FIXTURES_SETUP vortex_e2e_result)
  add_test(NAME vortex_e2e_inelastic_vs_elastic
    COMMAND ${GRAN_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/check_vortex_e2e.py ${vortex_e2e}/vortex.h5)
  set_tests_properties(vortex_e2e_inelastic_vs_elastic PROPERTIES
    FIXTURES_REQUIRED vortex_e2e_result PASS_REGULAR_EXPRESSION "vortex end-to-end: passed")
endif()
