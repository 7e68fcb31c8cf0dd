# Tests of gran::analysis. Test programs are named test_<thing>, built from test_<thing>.cpp.

# A gtest program `name` from the sources after it, linked to gran::analysis. Tests that drive
# gran-analyze through the command line (DRIVES_CLI) get its path as GRAN_ANALYZE, the source
# tree as GRAN_SOURCE_DIR and the HDF5 C API for inspecting result files.
function(gran_analysis_test name)
  cmake_parse_arguments(PARSE_ARGV 1 arg "DRIVES_CLI" "" "SOURCES;DISCOVER")
  add_executable(${name} ${arg_SOURCES})
  target_link_libraries(${name} PRIVATE gran::analysis GTest::gtest_main gran::warnings
    gran::tuning)
  if(arg_DRIVES_CLI)
    target_link_libraries(${name} PRIVATE ${HDF5_C_LIBRARIES})
    target_include_directories(${name} SYSTEM PRIVATE ${HDF5_C_INCLUDE_DIRS})
    target_compile_definitions(${name} PRIVATE GRAN_ANALYZE="$<TARGET_FILE:gran-analyze>"
      GRAN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
    add_dependencies(${name} gran-analyze)
  endif()
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 ${arg_DISCOVER})
endfunction()

# A test `name` that runs gran-sim --overwrite --quiet with the options after `fixture` (its -o
# among them) and sets up `fixture` for the tests that read the run.
function(gran_sim_run name fixture)
  add_test(NAME ${name} COMMAND $<TARGET_FILE:gran-sim> --overwrite --quiet ${ARGN})
  set_tests_properties(${name} PROPERTIES FIXTURES_SETUP ${fixture})
endfunction()

# pressure: kernel, fit and fit-range tests on synthetic data; the file driver on trajectories
# written with formats::TrajectoryWriter.
gran_analysis_test(test_pressure_kernel
  SOURCES pressure/test_pressure_kernel.cpp pressure/test_log_fit.cpp
  DISCOVER TEST_PREFIX "pressure.")
gran_analysis_test(test_pressure_run SOURCES pressure/test_pressure_run.cpp
  DISCOVER TEST_PREFIX "pressure.")

# pressure on the command line: four synthetic runs with G = 1.3 - 0.04 log2(L/26.3) (1 %
# scatter per interval), analyzed and fitted, written as .h5 and .csv, checked against
# data-schema/results/pressure.tsv, drawn by gran-plot; bad input gives the right exit codes.
add_executable(write_pressure_trajectory pressure/write_pressure_trajectory.cpp)
target_link_libraries(write_pressure_trajectory PRIVATE gran::formats gran::warnings gran::tuning)
set(pressure_dir ${CMAKE_CURRENT_BINARY_DIR}/pressure_cli)
file(MAKE_DIRECTORY ${pressure_dir})
set(pressure_check ${GRAN_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/pressure/check_pressure_result.py)
set(pressure_runs)
foreach(box 26.3 52.6 105.2 210.4)
  add_test(NAME pressure.cli.trajectory_L${box}
    COMMAND ${GRAN_PYTHON} -c
      "import math, subprocess, sys; L = float(sys.argv[2]); subprocess.run([sys.argv[1], sys.argv[3], sys.argv[2], repr(1.3 - 0.04 * math.log2(L / 26.3)), str(int(L * 10))], check=True)"
      $<TARGET_FILE:write_pressure_trajectory> ${box} ${pressure_dir}/L${box}.h5)
  set_tests_properties(pressure.cli.trajectory_L${box} PROPERTIES
    FIXTURES_SETUP pressure_cli_trajectories)
  list(APPEND pressure_runs ${pressure_dir}/L${box}.h5)
endforeach()
add_test(NAME pressure.cli.analyze
  COMMAND gran-analyze pressure ${pressure_runs} --fit --fit-range all --fit-range largest=3
    -o ${pressure_dir}/pressure.h5)
add_test(NAME pressure.cli.analyze_csv
  COMMAND gran-analyze pressure ${pressure_runs} --skip 10 --fit -o ${pressure_dir}/pressure.csv)
set_tests_properties(pressure.cli.analyze pressure.cli.analyze_csv PROPERTIES
  FIXTURES_REQUIRED pressure_cli_trajectories FIXTURES_SETUP pressure_cli_results
  PASS_REGULAR_EXPRESSION "fit 'all' \\(4 runs, L0 = 26.3\\).*paper \\(L0 = 52 sigma\\)")
add_test(NAME pressure.cli.fit_check
  COMMAND ${pressure_check} fit ${pressure_dir}/pressure.h5 1.3 -0.04)
add_test(NAME pressure.cli.schema
  COMMAND ${pressure_check} schema ${pressure_dir}/pressure.h5
    ${PROJECT_SOURCE_DIR}/data-schema/results/pressure.tsv)
add_test(NAME pressure.cli.errors
  COMMAND ${pressure_check} cli $<TARGET_FILE:gran-analyze> ${pressure_dir}/L26.3.h5
    ${pressure_dir}/errors)
add_test(NAME pressure.cli.archived_schema
  COMMAND ${pressure_check} archive $<TARGET_FILE:gran-analyze> ${pressure_dir}/L52.6.h5
    ${pressure_dir}/archive)
add_test(NAME pressure.plot
  COMMAND ${pressure_check} plot ${PROJECT_SOURCE_DIR}/analysis/plot/gran-plot
    ${pressure_dir}/pressure.h5 ${pressure_dir}/fig2.png)
set_tests_properties(pressure.cli.fit_check pressure.cli.schema pressure.cli.errors
  pressure.cli.archived_schema pressure.plot
  PROPERTIES FIXTURES_REQUIRED "pressure_cli_trajectories;pressure_cli_results")

# Foreign H5MD files (the LAMMPS and MDAnalysis layouts of tests/formats) lack the observables.
set(pressure_foreign ${PROJECT_BINARY_DIR}/tests/formats/fixtures)
add_test(NAME pressure.cli.foreign
  COMMAND ${pressure_check} foreign $<TARGET_FILE:gran-analyze>
    ${pressure_foreign}/foreign_lammps.h5md ${pressure_foreign}/foreign_mdanalysis.h5md)
set_tests_properties(pressure.cli.foreign PROPERTIES FIXTURES_REQUIRED formats_fixtures)

# currents end to end: elastic disks at nu = 0.5 (N = 256, 3000 sigma/v0, about 5 s) give
# Enskog's shear viscosity from the decay of C_perp (tolerances in check_currents_elastic.py).
if(TARGET gran-sim)
  set(currents_e2e ${CMAKE_CURRENT_BINARY_DIR}/currents_e2e)
  file(MAKE_DIRECTORY ${currents_e2e})
  gran_sim_run(currents.e2e.elastic_sim currents_elastic_run --particles 256 --packing 0.5
    --restitution elastic --forcing none --frame-interval 0.5 --duration 3000 --equilibrate 20
    --seed 21 --collision-log none -o ${currents_e2e}/elastic.h5)
  add_test(NAME currents.e2e.elastic_analyze
    COMMAND gran-analyze currents ${currents_e2e}/elastic.h5 --max-lag 40
      -o ${currents_e2e}/currents.h5)
  set_tests_properties(currents.e2e.elastic_analyze PROPERTIES
    FIXTURES_REQUIRED currents_elastic_run FIXTURES_SETUP currents_elastic_result)
  add_test(NAME currents.e2e.elastic_check
    COMMAND ${GRAN_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/check_currents_elastic.py
      ${currents_e2e}/currents.h5)
  set_tests_properties(currents.e2e.elastic_check PROPERTIES
    FIXTURES_REQUIRED "currents_elastic_run;currents_elastic_result")
endif()

# pressure end to end: an elastic run at nu = 0.5 must give Kolafa & Rottner's G = 1.55318.
# N = 1024 (finite-size effects below 1e-3), 200 frames of 2 sigma/v0: about 1.4e6 collisions
# at T = 1, so the error of G is about 1.3 / sqrt(1.4e6) = 0.1 % (the check needs < 0.5 %).
if(TARGET gran-sim)
  set(pressure_e2e ${CMAKE_CURRENT_BINARY_DIR}/pressure_e2e)
  file(MAKE_DIRECTORY ${pressure_e2e})
  gran_sim_run(pressure.e2e.elastic_sim pressure_elastic_run --particles 1024 --packing 0.5
    --restitution elastic --forcing none --frames 200 --frame-interval 2 --equilibrate 20
    --seed 61 --collision-log none -o ${pressure_e2e}/elastic.h5)
  add_test(NAME pressure.e2e.elastic_analyze
    COMMAND gran-analyze pressure ${pressure_e2e}/elastic.h5 -o ${pressure_e2e}/pressure.h5)
  set_tests_properties(pressure.e2e.elastic_analyze PROPERTIES
    FIXTURES_REQUIRED pressure_elastic_run FIXTURES_SETUP pressure_elastic_result)
  add_test(NAME pressure.e2e.elastic_check
    COMMAND ${pressure_check} elastic ${pressure_e2e}/pressure.h5)
  set_tests_properties(pressure.e2e.elastic_check PROPERTIES
    FIXTURES_REQUIRED "pressure_elastic_run;pressure_elastic_result")
  # Undriven with the paper's e(u): a cooling gas. No steady state for the automatic detection;
  # with --skip 0 the virial G and the cross-check G_u agree (every impulse is m (1+e) u / 2).
  gran_sim_run(pressure.e2e.cooling_sim pressure_cooling_run --particles 256 --packing 0.5
    --restitution paper --forcing none --frames 100 --frame-interval 1 --equilibrate 5 --seed 63
    --collision-log none -o ${pressure_e2e}/cooling.h5)
  add_test(NAME pressure.e2e.cooling_check
    COMMAND ${pressure_check} cooling $<TARGET_FILE:gran-analyze> ${pressure_e2e}/cooling.h5
      ${pressure_e2e}/cooling)
  set_tests_properties(pressure.e2e.cooling_check PROPERTIES FIXTURES_REQUIRED pressure_cooling_run)
endif()

# corr and collisions: kernels on synthetic frames and collision logs, FFT vs exact agreement,
# blocks within each seed of an ensemble; then on synthetic trajectory files, through the
# drivers and the command line.
foreach(thing corr_kernel corr_fft collisions_kernel ensemble_blocks current_correlation)
  gran_analysis_test(test_${thing} SOURCES test_${thing}.cpp)
endforeach()
foreach(thing corr_file collisions_file result_schema currents_file)
  gran_analysis_test(test_${thing} SOURCES test_${thing}.cpp DRIVES_CLI)
endforeach()

# Command line and gran-plot smoke tests on small synthetic trajectories (two box sizes).
add_executable(write_sample_trajectory write_sample_trajectory.cpp)
target_link_libraries(write_sample_trajectory PRIVATE gran::analysis ${HDF5_C_LIBRARIES}
  gran::warnings gran::tuning)
target_include_directories(write_sample_trajectory SYSTEM PRIVATE ${HDF5_C_INCLUDE_DIRS})
set(corr_smoke ${CMAKE_CURRENT_BINARY_DIR}/corr_smoke)
foreach(box 20 30)
  add_test(NAME corr_smoke_trajectory_L${box}
    COMMAND $<TARGET_FILE:write_sample_trajectory> ${corr_smoke}/L${box}.h5 ${box})
  set_tests_properties(corr_smoke_trajectory_L${box} PROPERTIES FIXTURES_SETUP corr_smoke_files)
endforeach()
add_test(NAME corr_smoke_analyze
  COMMAND $<TARGET_FILE:gran-analyze> corr ${corr_smoke}/L20.h5 ${corr_smoke}/L30.h5
    -o ${corr_smoke}/corr.h5)
add_test(NAME collisions_smoke_analyze
  COMMAND $<TARGET_FILE:gran-analyze> collisions ${corr_smoke}/L20.h5 ${corr_smoke}/L30.h5
    -o ${corr_smoke}/collisions.h5)
set_tests_properties(corr_smoke_analyze PROPERTIES FIXTURES_REQUIRED corr_smoke_files
  FIXTURES_SETUP corr_smoke_corr PASS_REGULAR_EXPRESSION "L30.h5: N = 540")
set_tests_properties(collisions_smoke_analyze PROPERTIES FIXTURES_REQUIRED corr_smoke_files
  FIXTURES_SETUP corr_smoke_collisions PASS_REGULAR_EXPRESSION "<v_c\\^2>/T = ")
# The figures: the PNG must exist and be more than 20 kB (a blank or failed figure is smaller).
# structure on the same files: the summary line, bad options (exit 2, naming the option) and a
# file that is not HDF5 (exit 3, naming the file); the regex needs both message and status. The schema check is in test_result_schema.
add_test(NAME structure_smoke_analyze
  COMMAND $<TARGET_FILE:gran-analyze> structure ${corr_smoke}/L20.h5 ${corr_smoke}/L30.h5
    --blocks 3 -o ${corr_smoke}/structure.h5)
set_tests_properties(structure_smoke_analyze PROPERTIES FIXTURES_REQUIRED corr_smoke_files
  FIXTURES_SETUP corr_smoke_structure PASS_REGULAR_EXPRESSION "L30.h5: N = 540, L = 30, 6 frame\\(s\\), method direct, T = [0-9.]+; s_par/T = [0-9.]+, s_perp/T = [0-9.]+ at k = 0.2[0-9]+.*wrote .*structure.h5 \\(2 table")
foreach(bad "dk;-1;--dk: expected a positive bin width" "kmax;0;--kmax: expected a positive wave number"
    "blocks;0;--blocks: expected at least 1" "method;fft;--method: fft not in"
    "frames;9:20;L20.h5: --frames 9:20")
  list(GET bad 0 option)
  list(GET bad 1 value)
  list(GET bad 2 message)
  add_test(NAME structure_cli_bad_${option}
    COMMAND sh -c "$<TARGET_FILE:gran-analyze> structure ${corr_smoke}/L20.h5 --${option} ${value} -o ${corr_smoke}/bad.h5 2>&1; test $? -eq 2 && echo exit-status-2")
  set_tests_properties(structure_cli_bad_${option} PROPERTIES FIXTURES_REQUIRED corr_smoke_files
    PASS_REGULAR_EXPRESSION "${message}.*exit-status-2")
endforeach()
add_test(NAME structure_cli_not_hdf5
  COMMAND sh -c "echo text > ${corr_smoke}/text.h5; $<TARGET_FILE:gran-analyze> structure ${corr_smoke}/text.h5 -o ${corr_smoke}/bad.h5 2>&1; test $? -eq 3 && echo exit-status-3")
set_tests_properties(structure_cli_not_hdf5 PROPERTIES FIXTURES_REQUIRED corr_smoke_files
  PASS_REGULAR_EXPRESSION "text.h5: /: expected an HDF5 file.*exit-status-3")

# currents on the same files (6 frames: lags of one frame): the summary line; its result feeds
# the figure's smoke test. Bad input is tested in test_currents_file.
add_test(NAME currents_smoke_analyze
  COMMAND $<TARGET_FILE:gran-analyze> currents ${corr_smoke}/L20.h5 ${corr_smoke}/L30.h5
    --blocks 3 -o ${corr_smoke}/currents.h5)
set_tests_properties(currents_smoke_analyze PROPERTIES FIXTURES_REQUIRED corr_smoke_files
  FIXTURES_SETUP corr_smoke_currents PASS_REGULAR_EXPRESSION "L30.h5: N = 540, L = 30, 1 seed\\(s\\), 6 frame\\(s\\), interval 1, max lag 1 \\(1 frames\\), 8 shell\\(s\\).*wrote .*currents.h5 \\(4 table")

# A foreign H5MD file has no stored parameters, so no state: --ensemble refuses it (exit 3).
add_test(NAME structure_cli_ensemble_foreign
  COMMAND sh -c "$<TARGET_FILE:gran-analyze> structure --ensemble ${PROJECT_BINARY_DIR}/tests/formats/fixtures/foreign_mdanalysis.h5md -o ${corr_smoke}/bad.h5 2>&1; test $? -eq 3 && echo exit-status-3")
set_tests_properties(structure_cli_ensemble_foreign PROPERTIES FIXTURES_REQUIRED formats_fixtures
  PASS_REGULAR_EXPRESSION "foreign_mdanalysis.h5md: /parameters: expected the stored run parameters.*exit-status-3")

# Every analysis's CSV result (one table per file), read back with pandas, equals its .h5
# result table by table (check_csv_tables.py).
add_test(NAME csv_results_equal_h5
  COMMAND ${GRAN_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/check_csv_tables.py
    $<TARGET_FILE:gran-analyze> ${CMAKE_CURRENT_BINARY_DIR}/csv_results ${corr_smoke}/L20.h5
    ${corr_smoke}/L30.h5 ${pressure_dir}/L26.3.h5 ${pressure_dir}/L52.6.h5
    ${pressure_dir}/L105.2.h5)
set_tests_properties(csv_results_equal_h5 PROPERTIES
  FIXTURES_REQUIRED "corr_smoke_files;pressure_cli_trajectories")

foreach(figure corr collisions structure currents)
  add_test(NAME ${figure}_plot_smoke
    COMMAND ${GRAN_PYTHON} -c
      "import subprocess, os, sys; d = sys.argv[1]; f = sys.argv[2]; out = os.path.join(d, f + '.png'); subprocess.run([sys.argv[3], f, os.path.join(d, f + '.h5'), '-o', out], check=True); sys.exit(0 if os.path.getsize(out) > 20000 else 1)"
      ${corr_smoke} ${figure} ${PROJECT_SOURCE_DIR}/analysis/plot/gran-plot)
  set_tests_properties(${figure}_plot_smoke PROPERTIES FIXTURES_REQUIRED corr_smoke_${figure})
endforeach()
# gran-plot structure refuses a bad --kmax (exit 2) and a result of another kind (exit 3).
add_test(NAME structure_plot_bad_kmax
  COMMAND sh -c "${PROJECT_SOURCE_DIR}/analysis/plot/gran-plot structure ${corr_smoke}/structure.h5 --kmax -1 -o ${corr_smoke}/bad.png 2>&1; test $? -eq 2 && echo exit-status-2")
set_tests_properties(structure_plot_bad_kmax PROPERTIES FIXTURES_REQUIRED corr_smoke_structure
  PASS_REGULAR_EXPRESSION "--kmax -1: expected a positive wave number.*exit-status-2")
# gran-plot currents refuses a bad --shells (exit 2).
add_test(NAME currents_plot_bad_shells
  COMMAND sh -c "${PROJECT_SOURCE_DIR}/analysis/plot/gran-plot currents ${corr_smoke}/currents.h5 --shells 0 -o ${corr_smoke}/bad.png 2>&1; test $? -eq 2 && echo exit-status-2")
set_tests_properties(currents_plot_bad_shells PROPERTIES FIXTURES_REQUIRED corr_smoke_currents
  PASS_REGULAR_EXPRESSION "--shells 0: expected at least 1.*exit-status-2")
add_test(NAME structure_plot_wrong_kind
  COMMAND sh -c "${PROJECT_SOURCE_DIR}/analysis/plot/gran-plot structure ${corr_smoke}/corr.h5 -o ${corr_smoke}/bad.png 2>&1; test $? -eq 3 && echo exit-status-3")
set_tests_properties(structure_plot_wrong_kind PROPERTIES FIXTURES_REQUIRED corr_smoke_corr
  PASS_REGULAR_EXPRESSION "corr.h5: /gran_result: expected kind 'structure', found 'corr'.*exit-status-3")
gran_analysis_test(test_flow_field SOURCES test_flow_field.cpp)
set(fontconfig_lsan "LSAN_OPTIONS=suppressions=${CMAKE_CURRENT_SOURCE_DIR}/lsan_fontconfig.supp")
gran_analysis_test(test_snapshot SOURCES test_snapshot.cpp
  DISCOVER PROPERTIES ENVIRONMENT "${fontconfig_lsan}")
target_link_libraries(test_snapshot PRIVATE PkgConfig::CAIRO)
gran_analysis_test(test_vortex_run SOURCES test_vortex_run.cpp)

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
  COMMAND sh -c "$<TARGET_FILE:gran-analyze> vortex ${vortex_smoke}/none.h5 -o ${vortex_smoke}/x.h5; test $? -eq 2")
add_test(NAME vortex_cli_bad_extent
  COMMAND sh -c "$<TARGET_FILE:gran-analyze> vortex ${vortex_smoke}/flow.h5 --extent 30 -o ${vortex_smoke}/x.h5 2>&1; test $? -eq 2")
set_tests_properties(vortex_cli_bad_extent PROPERTIES FIXTURES_REQUIRED vortex_smoke_file
  PASS_REGULAR_EXPRESSION "flow.h5: --extent 30")
add_test(NAME snapshot_cli_bad_frame
  COMMAND sh -c "$<TARGET_FILE:gran-analyze> snapshot ${vortex_smoke}/flow.h5 --frame 99 -o ${vortex_smoke}/x.png 2>&1; test $? -eq 2")
set_tests_properties(snapshot_cli_bad_frame PROPERTIES FIXTURES_REQUIRED vortex_smoke_file
  PASS_REGULAR_EXPRESSION "flow.h5: --frame 99")
add_test(NAME vortex_cli_frames_outside_file
  COMMAND sh -c "$<TARGET_FILE:gran-analyze> vortex ${vortex_smoke}/flow.h5 --extent 5 --frames 5:2 -o ${vortex_smoke}/x.h5 2>&1; test $? -eq 2")
set_tests_properties(vortex_cli_frames_outside_file PROPERTIES FIXTURES_REQUIRED vortex_smoke_file
  PASS_REGULAR_EXPRESSION "flow.h5: --frames 5:2")
# A bad -o fails before any file is read: wrong extension, missing directory.
add_test(NAME vortex_cli_bad_output_extension
  COMMAND sh -c "$<TARGET_FILE:gran-analyze> vortex ${vortex_smoke}/flow.h5 --extent 5 -o ${vortex_smoke}/x.txt 2>&1; test $? -eq 2")
set_tests_properties(vortex_cli_bad_output_extension PROPERTIES FIXTURES_REQUIRED vortex_smoke_file
  PASS_REGULAR_EXPRESSION "-o: expected a file name ending in .h5 .*x.txt")
add_test(NAME vortex_cli_missing_output_directory
  COMMAND sh -c "$<TARGET_FILE:gran-analyze> vortex ${vortex_smoke}/flow.h5 --extent 5 -o ${vortex_smoke}/no_such_dir/x.h5 2>&1; test $? -eq 2")
set_tests_properties(vortex_cli_missing_output_directory PROPERTIES
  FIXTURES_REQUIRED vortex_smoke_file
  PASS_REGULAR_EXPRESSION "no_such_dir/x.h5: expected an existing directory")

# End to end on a real gran-sim run: elastic disks at nu = 0.5, N = 1000, 40 frames 2 sigma/v0
# apart (about 14 collisions per particle between frames, so frames are independent), every
# collision logged (~3e5). The run takes a few seconds; the checks are in the gtest.
if(TARGET gran-sim)
  set(corr_elastic_run ${CMAKE_CURRENT_BINARY_DIR}/corr_elastic_run.h5)
  gran_sim_run(corr_elastic_run corr_elastic --particles 1000 --packing 0.5 --restitution elastic
    --forcing none --frames 42 --frame-interval 2.0 --equilibrate 20 --seed 11
    --collision-log all -o ${corr_elastic_run})
  gran_analysis_test(test_corr_elastic_e2e SOURCES test_corr_elastic_e2e.cpp DRIVES_CLI
    DISCOVER PROPERTIES FIXTURES_REQUIRED corr_elastic)
  target_compile_definitions(test_corr_elastic_e2e PRIVATE GRAN_ELASTIC_RUN="${corr_elastic_run}")
endif()

# End to end with the real simulator (paper Fig. 4): white noise at T ~ 1.05 against elastic
# disks, nu = 0.5, N = 1762, 40 frames each (a few seconds). Thresholds and their reasons are in
# check_vortex_e2e.py.
if(TARGET gran-sim)
  set(vortex_e2e ${CMAKE_CURRENT_BINARY_DIR}/vortex_e2e)
  add_test(NAME vortex_e2e_directory COMMAND ${CMAKE_COMMAND} -E make_directory ${vortex_e2e})
  set_tests_properties(vortex_e2e_directory PROPERTIES FIXTURES_SETUP vortex_e2e_directory)
  add_test(NAME vortex_e2e_white_noise
    COMMAND $<TARGET_FILE:gran-sim> --overwrite --particles 1762 --packing 0.5 --restitution paper
      --forcing white-noise --kick 0.63 --initial-temperature 1.05 --equilibrate 200
      --frames 40 --frame-interval 0.7 --seed 7 --quiet -o ${vortex_e2e}/white_noise.h5)
  add_test(NAME vortex_e2e_elastic
    COMMAND $<TARGET_FILE:gran-sim> --overwrite --particles 1762 --packing 0.5 --restitution elastic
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

# movie: frame counts, the first frame against snapshot, the fixed colour range and the
# refusals, on a white-noise run of 400 disks and 12 frames (under a second; the test under a
# minute, most of it ffmpeg).
if(TARGET gran-sim)
  set(movie_dir ${CMAKE_CURRENT_BINARY_DIR}/movie)
  file(MAKE_DIRECTORY ${movie_dir})
  gran_sim_run(movie_run movie_run --particles 400 --packing 0.4 --forcing white-noise
    --kick 0.63 --initial-temperature 1 --frames 12 --frame-interval 0.5 --equilibrate 5
    --seed 3 --collision-log none -o ${movie_dir}/run.h5)
  add_test(NAME movie.cli
    COMMAND ${GRAN_PYTHON} -m pytest -q -p no:cacheprovider --basetemp=${movie_dir}/tmp
      ${CMAKE_CURRENT_SOURCE_DIR}/test_movie.py)
  set_tests_properties(movie.cli PROPERTIES FIXTURES_REQUIRED movie_run TIMEOUT 300
    ENVIRONMENT "GRAN_ANALYZE=$<TARGET_FILE:gran-analyze>;GRAN_MOVIE_RUN=${movie_dir}/run.h5;${fontconfig_lsan}")
endif()

# structure: velocity structure factors on synthetic frames (analytic limits, direct vs
# gridded, the Hankel relations, the result table against data-schema/results/structure.tsv).
gran_analysis_test(test_structure_factor SOURCES test_structure_factor.cpp)
target_compile_definitions(test_structure_factor PRIVATE GRAN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# structure end to end: elastic disks at nu = 0.5, N = 400 (L = 25 sigma), 102 frames 2 sigma/v0
# apart (the first two skipped), no collision log. The run takes a few seconds.
if(TARGET gran-sim)
  set(structure_elastic_run ${CMAKE_CURRENT_BINARY_DIR}/structure_elastic_run.h5)
  gran_sim_run(structure_elastic_run structure_elastic --particles 400 --packing 0.5
    --restitution elastic --forcing none --frames 102 --frame-interval 2.0 --equilibrate 20
    --seed 23 --collision-log none -o ${structure_elastic_run})
  gran_analysis_test(test_structure_factor_elastic SOURCES test_structure_factor_elastic.cpp
    DISCOVER PROPERTIES FIXTURES_REQUIRED structure_elastic)
  target_compile_definitions(test_structure_factor_elastic PRIVATE
    GRAN_STRUCTURE_ELASTIC_RUN="${structure_elastic_run}")

  # structure end to end on a driven run: the Hankel relations from corr's correlations plus
  # the box's corners against the direct S(k) (test_structure_factor_driven.cpp). White noise,
  # constant e = 0.97, nu = 0.5, N = 800 (L = 35.4 sigma), T = 1, 100 frames 2 sigma/v0 apart;
  # a few seconds.
  set(structure_driven_run ${CMAKE_CURRENT_BINARY_DIR}/structure_driven_run.h5)
  gran_sim_run(structure_driven_run structure_driven --particles 800 --packing 0.5
    --restitution constant --epsilon 0.97 --forcing white-noise --target-temperature 1
    --initial-temperature 1 --equilibrate 200 --frames 100 --frame-interval 2 --seed 29
    --collision-log none -o ${structure_driven_run})
  gran_analysis_test(test_structure_factor_driven SOURCES test_structure_factor_driven.cpp
    DISCOVER PROPERTIES FIXTURES_REQUIRED structure_driven)
  target_compile_definitions(test_structure_factor_driven PRIVATE
    GRAN_STRUCTURE_DRIVEN_RUN="${structure_driven_run}")

  # structure --ensemble: two seeds of one elastic state at nu = 0.5 (a1, a2; a2 runs longer,
  # which does not change the state) and one at nu = 0.4 (b); N = 200, 12-15 frames, under a
  # second each.
  set(structure_ensemble ${CMAKE_CURRENT_BINARY_DIR}/structure_ensemble)
  add_test(NAME structure_ensemble_directory
    COMMAND ${CMAKE_COMMAND} -E make_directory ${structure_ensemble})
  set_tests_properties(structure_ensemble_directory PROPERTIES
    FIXTURES_SETUP structure_ensemble_directory)
  foreach(run "a1;0.5;12;1" "a2;0.5;15;2" "b;0.4;12;1")
    list(GET run 0 name)
    list(GET run 1 packing)
    list(GET run 2 frames)
    list(GET run 3 seed)
    add_test(NAME structure_ensemble_${name}
      COMMAND $<TARGET_FILE:gran-sim> --overwrite --particles 200 --packing ${packing}
        --restitution elastic --forcing none --frames ${frames} --frame-interval 1.0
        --equilibrate 10 --seed ${seed} --collision-log none --quiet
        -o ${structure_ensemble}/${name}.h5)
    set_tests_properties(structure_ensemble_${name} PROPERTIES
      FIXTURES_REQUIRED structure_ensemble_directory FIXTURES_SETUP structure_ensemble_runs)
  endforeach()
  # corr, collisions, vortex and pressure --ensemble: two seeds of a white-noise state and one
  # run at another packing, long enough for pressure's transient detection (40 intervals).
  foreach(run "w1;0.5;1" "w2;0.5;2" "v;0.4;1")
    list(GET run 0 name)
    list(GET run 1 packing)
    list(GET run 2 seed)
    add_test(NAME ensemble_analyses_${name}
      COMMAND $<TARGET_FILE:gran-sim> --overwrite --particles 200 --packing ${packing}
        --forcing white-noise --kick 0.63 --initial-temperature 1.0 --frames 60
        --frame-interval 1.0 --equilibrate 10 --seed ${seed} --collision-log all --quiet
        -o ${structure_ensemble}/${name}.h5)
    set_tests_properties(ensemble_analyses_${name} PROPERTIES
      FIXTURES_REQUIRED structure_ensemble_directory FIXTURES_SETUP ensemble_analyses_runs)
  endforeach()
  gran_analysis_test(test_ensemble_analyses SOURCES test_ensemble_analyses.cpp
    DISCOVER PROPERTIES FIXTURES_REQUIRED ensemble_analyses_runs)
  target_compile_definitions(test_ensemble_analyses PRIVATE
    GRAN_ENSEMBLE_DIR="${structure_ensemble}")
  gran_analysis_test(test_structure_ensemble SOURCES test_structure_ensemble.cpp
    DISCOVER PROPERTIES FIXTURES_REQUIRED structure_ensemble_runs)
  target_compile_definitions(test_structure_ensemble PRIVATE
    GRAN_ENSEMBLE_DIR="${structure_ensemble}")
endif()
