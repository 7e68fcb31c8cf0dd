# Tests of gran::analysis.

# pressure (issue 6): kernel, fit and fit-range tests on synthetic data.
add_executable(pressure_kernel_test pressure/pressure_kernel_test.cpp pressure/log_fit_test.cpp)
target_link_libraries(pressure_kernel_test PRIVATE gran::analysis GTest::gtest_main
  gran::warnings gran::tuning)
gtest_discover_tests(pressure_kernel_test TEST_PREFIX "pressure.")
