# Tests of gran::formats.

add_executable(test_formats_roundtrip test_roundtrip.cpp)
target_link_libraries(test_formats_roundtrip PRIVATE gran::formats GTest::gtest_main
  gran::warnings gran::tuning)
gtest_discover_tests(test_formats_roundtrip DISCOVERY_TIMEOUT 30)

# Writes frames in a loop; the crash-safety test SIGKILLs it (not installed).
add_executable(gran_crash_writer crash_writer.cpp)
target_link_libraries(gran_crash_writer PRIVATE gran::formats gran::warnings gran::tuning)

add_executable(test_formats_crash_safety test_crash_safety.cpp)
target_link_libraries(test_formats_crash_safety PRIVATE gran::formats GTest::gtest_main
  gran::warnings gran::tuning)
target_compile_definitions(test_formats_crash_safety PRIVATE
  GRAN_CRASH_WRITER="$<TARGET_FILE:gran_crash_writer>")
add_dependencies(test_formats_crash_safety gran_crash_writer)
gtest_discover_tests(test_formats_crash_safety DISCOVERY_TIMEOUT 30 PROPERTIES TIMEOUT 120)
