# Tests of gran::sim (issue 3). Each physics check runs in well under a minute in Release.

add_executable(test_sim_kernels test_sim_kernels.cpp)
target_link_libraries(test_sim_kernels PRIVATE gran::sim GTest::gtest_main gran::warnings
  gran::tuning)
gtest_discover_tests(test_sim_kernels DISCOVERY_TIMEOUT 30)
