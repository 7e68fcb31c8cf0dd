# Tests of gran::sim (issue 3). Each physics check runs in well under a minute in Release.

add_executable(test_sim_kernels test_sim_kernels.cpp)
target_link_libraries(test_sim_kernels PRIVATE gran::sim GTest::gtest_main gran::warnings
  gran::tuning)
gtest_discover_tests(test_sim_kernels DISCOVERY_TIMEOUT 30)

add_executable(test_parabolic_contact test_parabolic_contact.cpp)
target_link_libraries(test_parabolic_contact PRIVATE gran::sim GTest::gtest_main gran::warnings gran::tuning)
gtest_discover_tests(test_parabolic_contact)

add_executable(test_forcing_baths test_forcing_baths.cpp)
target_link_libraries(test_forcing_baths PRIVATE gran::sim GTest::gtest_main gran::warnings gran::tuning)
gtest_discover_tests(test_forcing_baths)

add_executable(test_forcing_calibration test_forcing_calibration.cpp)
target_link_libraries(test_forcing_calibration PRIVATE gran::sim GTest::gtest_main gran::warnings gran::tuning)
gtest_discover_tests(test_forcing_calibration)

add_executable(test_forcing_engine test_forcing_engine.cpp)
target_link_libraries(test_forcing_engine PRIVATE gran::sim GTest::gtest_main gran::warnings gran::tuning)
gtest_discover_tests(test_forcing_engine)
