# Tests of gran::analysis.

# pressure (issue 6): kernel, fit and fit-range tests on synthetic data.
add_executable(pressure_kernel_test pressure/pressure_kernel_test.cpp pressure/log_fit_test.cpp)
target_link_libraries(pressure_kernel_test PRIVATE gran::analysis GTest::gtest_main
  gran::warnings gran::tuning)
gtest_discover_tests(pressure_kernel_test TEST_PREFIX "pressure.")

# pressure: the file driver on trajectories written with formats::TrajectoryWriter.
add_executable(pressure_file_test pressure/pressure_run_test.cpp)
target_link_libraries(pressure_file_test PRIVATE gran::analysis gran::formats GTest::gtest_main
  gran::warnings gran::tuning)
gtest_discover_tests(pressure_file_test TEST_PREFIX "pressure.")

# pressure end to end: an elastic run at nu = 0.5 must give Kolafa & Rottner's G = 1.55318.
# N = 1024 (finite-size effects below 1e-3), 200 frames of 2 sigma/v0: about 1.4e6 collisions
# at T = 1, so the error of G is about 1.3 / sqrt(1.4e6) = 0.1 % (the check needs < 0.5 %).
if(TARGET gran-sim)
  set(pressure_dir ${CMAKE_CURRENT_BINARY_DIR}/pressure_e2e)
  file(MAKE_DIRECTORY ${pressure_dir})
  set(pressure_check ${GRAN_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/pressure/check_pressure_result.py)
  add_test(NAME pressure.e2e.elastic_sim
    COMMAND gran-sim --particles 1024 --packing 0.5 --restitution elastic --forcing none
      --frames 200 --frame-interval 2 --equilibrate 20 --seed 61 -o ${pressure_dir}/elastic.h5)
  add_test(NAME pressure.e2e.small_sim
    COMMAND gran-sim --particles 256 --packing 0.5 --restitution elastic --forcing none
      --frames 100 --frame-interval 2 --equilibrate 20 --seed 62 -o ${pressure_dir}/small.h5)
  set_tests_properties(pressure.e2e.elastic_sim pressure.e2e.small_sim PROPERTIES
    FIXTURES_SETUP pressure_trajectories)
  add_test(NAME pressure.e2e.elastic_analyze
    COMMAND gran-analyze pressure ${pressure_dir}/elastic.h5 -o ${pressure_dir}/elastic_pressure.h5)
  add_test(NAME pressure.e2e.fit_analyze
    COMMAND gran-analyze pressure ${pressure_dir}/small.h5 ${pressure_dir}/elastic.h5 --skip 10
      --fit -o ${pressure_dir}/fit_pressure.h5)
  set_tests_properties(pressure.e2e.elastic_analyze pressure.e2e.fit_analyze PROPERTIES
    FIXTURES_REQUIRED pressure_trajectories FIXTURES_SETUP pressure_results)
  add_test(NAME pressure.e2e.elastic_check
    COMMAND ${pressure_check} elastic ${pressure_dir}/elastic_pressure.h5)
  add_test(NAME pressure.e2e.schema
    COMMAND ${pressure_check} schema ${pressure_dir}/fit_pressure.h5
      ${PROJECT_SOURCE_DIR}/data-schema/results/pressure.tsv)
  add_test(NAME pressure.e2e.cli_errors
    COMMAND ${pressure_check} cli $<TARGET_FILE:gran-analyze> ${pressure_dir}/small.h5
      ${pressure_dir}/cli)
  add_test(NAME pressure.plot
    COMMAND ${pressure_check} plot ${PROJECT_SOURCE_DIR}/analysis/plot/gran-plot
      ${pressure_dir}/fit_pressure.h5 ${pressure_dir}/fig2.png)
  set_tests_properties(pressure.e2e.elastic_check pressure.e2e.schema pressure.e2e.cli_errors
    pressure.plot PROPERTIES FIXTURES_REQUIRED "pressure_trajectories;pressure_results")
endif()
