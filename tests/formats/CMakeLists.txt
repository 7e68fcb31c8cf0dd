# Tests of gran::formats.

add_executable(test_formats_roundtrip test_roundtrip.cpp)
target_link_libraries(test_formats_roundtrip PRIVATE gran::formats GTest::gtest_main
  gran::warnings gran::tuning)
gtest_discover_tests(test_formats_roundtrip DISCOVERY_TIMEOUT 30)

# Writes frames in a loop; the crash-safety test SIGKILLs it (not installed).
add_executable(gran_crash_writer crash_writer.cpp)
target_link_libraries(gran_crash_writer PRIVATE gran::formats gran::warnings gran::tuning)

add_executable(test_formats_crash_safety test_crash_safety.cpp)
target_link_libraries(test_formats_crash_safety PRIVATE gran::formats ${HDF5_C_LIBRARIES}
  GTest::gtest_main gran::warnings gran::tuning)
target_include_directories(test_formats_crash_safety SYSTEM PRIVATE ${HDF5_C_INCLUDE_DIRS})
target_compile_definitions(test_formats_crash_safety PRIVATE
  GRAN_CRASH_WRITER="$<TARGET_FILE:gran_crash_writer>")
add_dependencies(test_formats_crash_safety gran_crash_writer)
gtest_discover_tests(test_formats_crash_safety DISCOVERY_TIMEOUT 30 PROPERTIES TIMEOUT 120)

# Fixtures: a complete gran sample (crash_writer run to the end), then foreign layouts, bad
# inputs and MDAnalysis/h5dump/h5repack read-backs made by make_fixtures.py.
find_program(GRAN_H5DUMP h5dump REQUIRED)
find_program(GRAN_H5REPACK h5repack REQUIRED)
set(GRAN_FORMATS_FIXTURES ${CMAKE_CURRENT_BINARY_DIR}/fixtures)
file(MAKE_DIRECTORY ${GRAN_FORMATS_FIXTURES})
add_test(NAME formats_fixture_sample
  COMMAND $<TARGET_FILE:gran_crash_writer> ${GRAN_FORMATS_FIXTURES}/gran_sample.h5md 6 5)
set_tests_properties(formats_fixture_sample PROPERTIES FIXTURES_SETUP formats_sample)
add_test(NAME formats_fixture_files
  COMMAND ${GRAN_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/make_fixtures.py ${GRAN_FORMATS_FIXTURES}
    ${GRAN_FORMATS_FIXTURES}/gran_sample.h5md ${GRAN_H5DUMP} ${GRAN_H5REPACK})
set_tests_properties(formats_fixture_files PROPERTIES
  FIXTURES_SETUP formats_fixtures FIXTURES_REQUIRED formats_sample TIMEOUT 120)

add_executable(test_formats_foreign test_foreign.cpp)
target_link_libraries(test_formats_foreign PRIVATE gran::formats GTest::gtest_main
  gran::warnings gran::tuning)
target_compile_definitions(test_formats_foreign PRIVATE
  GRAN_FIXTURE_DIR="${GRAN_FORMATS_FIXTURES}" GRAN_ANALYZE="$<TARGET_FILE:gran-analyze>")
add_dependencies(test_formats_foreign gran-analyze)
gtest_discover_tests(test_formats_foreign DISCOVERY_TIMEOUT 30
  PROPERTIES FIXTURES_REQUIRED formats_fixtures)

add_executable(test_formats_schema test_schema.cpp)
target_link_libraries(test_formats_schema PRIVATE gran::formats GTest::gtest_main
  gran::warnings gran::tuning)
target_compile_definitions(test_formats_schema PRIVATE
  GRAN_SCHEMA_TSV="${PROJECT_SOURCE_DIR}/data-schema/trajectory.tsv")
gtest_discover_tests(test_formats_schema DISCOVERY_TIMEOUT 30)

# gran::formats' private headers, for the tests of its HDF5 drivers and RowAppender.
set(GRAN_FORMATS_PRIVATE_INCLUDES ${PROJECT_SOURCE_DIR}/formats/src
  ${PROJECT_SOURCE_DIR}/formats/src/hdf5_internals)

# The ordered-write driver under a kill after every write: interposes pwrite and ftruncate, so
# it is its own executable.
find_package(ZLIB REQUIRED)
add_executable(test_formats_ordered_write test_ordered_write_driver.cpp)
target_link_libraries(test_formats_ordered_write PRIVATE gran::formats ${HDF5_C_LIBRARIES}
  ZLIB::ZLIB ${CMAKE_DL_LIBS} GTest::gtest_main gran::warnings gran::tuning)
target_include_directories(test_formats_ordered_write PRIVATE ${GRAN_FORMATS_PRIVATE_INCLUDES})
target_include_directories(test_formats_ordered_write SYSTEM PRIVATE ${HDF5_C_INCLUDE_DIRS})
gtest_discover_tests(test_formats_ordered_write DISCOVERY_TIMEOUT 30 PROPERTIES TIMEOUT 300)

# The HDF5 driver of the readers.
add_executable(test_formats_checked_read_driver test_checked_read_driver.cpp)
target_link_libraries(test_formats_checked_read_driver PRIVATE gran::formats ${HDF5_C_LIBRARIES}
  GTest::gtest_main gran::warnings gran::tuning)
target_include_directories(test_formats_checked_read_driver PRIVATE
  ${GRAN_FORMATS_PRIVATE_INCLUDES})
target_include_directories(test_formats_checked_read_driver SYSTEM PRIVATE
  ${HDF5_C_INCLUDE_DIRS})
gtest_discover_tests(test_formats_checked_read_driver DISCOVERY_TIMEOUT 30)

add_executable(test_formats_row_appender test_row_appender.cpp)
target_link_libraries(test_formats_row_appender PRIVATE gran::formats ${HDF5_C_LIBRARIES}
  GTest::gtest_main gran::warnings gran::tuning)
target_include_directories(test_formats_row_appender PRIVATE ${GRAN_FORMATS_PRIVATE_INCLUDES})
target_include_directories(test_formats_row_appender SYSTEM PRIVATE ${HDF5_C_INCLUDE_DIRS})
gtest_discover_tests(test_formats_row_appender DISCOVERY_TIMEOUT 30)

# The configure-time HDF5 version check (cmake/GranHdf5Version.cmake): the verified series are
# accepted, any other version is refused unless GRAN_ALLOW_UNTESTED_HDF5 is set.
foreach(case IN ITEMS "1.10.8:accepted" "1.10.11:accepted" "1.14.5:accepted" "1.14.6:accepted"
    "1.10.7:refused" "1.12.2:refused" "1.14.4:refused" "1.15.0:refused" "2.0.0:refused")
  string(REPLACE ":" ";" case "${case}")
  list(GET case 0 version)
  list(GET case 1 outcome)
  add_test(NAME formats.hdf5_version.${version}
    COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DVERSION=${version}
      -P ${CMAKE_CURRENT_SOURCE_DIR}/check_hdf5_version.cmake)
  if(outcome STREQUAL "accepted")
    set_tests_properties(formats.hdf5_version.${version} PROPERTIES
      PASS_REGULAR_EXPRESSION "HDF5 ${version} accepted")
  else()
    set_tests_properties(formats.hdf5_version.${version} PROPERTIES
      PASS_REGULAR_EXPRESSION "found HDF5[ \n]+\"${version}\"")
  endif()
endforeach()
add_test(NAME formats.hdf5_version.override
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DVERSION=1.12.2
    -DGRAN_ALLOW_UNTESTED_HDF5=ON -P ${CMAKE_CURRENT_SOURCE_DIR}/check_hdf5_version.cmake)
set_tests_properties(formats.hdf5_version.override PROPERTIES
  PASS_REGULAR_EXPRESSION "HDF5 1.12.2 accepted")
