# Tests of gran::sim.

add_executable(test_parabolic_contact test_parabolic_contact.cpp)
target_link_libraries(test_parabolic_contact PRIVATE gran::sim GTest::gtest_main gran::warnings gran::tuning)
gtest_discover_tests(test_parabolic_contact)
