# Tests of gran::analysis.

add_executable(test_flow_field test_flow_field.cpp)
target_link_libraries(test_flow_field PRIVATE gran::analysis GTest::gtest_main gran::warnings gran::tuning)
gtest_discover_tests(test_flow_field)

add_executable(test_snapshot test_snapshot.cpp)
target_link_libraries(test_snapshot PRIVATE gran::analysis PkgConfig::CAIRO GTest::gtest_main
  gran::warnings gran::tuning)
gtest_discover_tests(test_snapshot)

add_executable(test_vortex_run test_vortex_run.cpp)
target_link_libraries(test_vortex_run PRIVATE gran::analysis GTest::gtest_main gran::warnings
  gran::tuning)
gtest_discover_tests(test_vortex_run DISCOVERY_TIMEOUT 30)
