# Tests of gran::analysis.
include(GoogleTest)

# Python checks (MDAnalysis, h5py) run with ${GRAN_PYTHON}, set at the top level.

# corr and collisions: kernels on synthetic frames and collision logs, FFT vs exact agreement.
foreach(name corr_kernel_test corr_fft_test collisions_kernel_test)
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE gran::analysis GTest::gtest_main gran::warnings gran::tuning)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60)
endforeach()

# corr and collisions on synthetic trajectory files, through the drivers and the command line.
foreach(name corr_file_test collisions_file_test)
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE gran::analysis ${HDF5_C_LIBRARIES} GTest::gtest_main
    gran::warnings gran::tuning)
  target_include_directories(${name} SYSTEM PRIVATE ${HDF5_C_INCLUDE_DIRS})
  target_compile_definitions(${name} PRIVATE GRAN_ANALYZE="$<TARGET_FILE:gran-analyze>")
  add_dependencies(${name} gran-analyze)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60)
endforeach()
