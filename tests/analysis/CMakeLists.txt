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
foreach(name corr_file_test collisions_file_test result_schema_test)
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE gran::analysis ${HDF5_C_LIBRARIES} GTest::gtest_main
    gran::warnings gran::tuning)
  target_include_directories(${name} SYSTEM PRIVATE ${HDF5_C_INCLUDE_DIRS})
  target_compile_definitions(${name} PRIVATE GRAN_ANALYZE="$<TARGET_FILE:gran-analyze>"
    GRAN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  add_dependencies(${name} gran-analyze)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60)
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
foreach(figure corr collisions)
  add_test(NAME ${figure}_plot_smoke
    COMMAND ${GRAN_PYTHON} -c
      "import subprocess, os, sys; d = sys.argv[1]; f = sys.argv[2]; out = os.path.join(d, f + '.png'); subprocess.run([sys.argv[3], f, os.path.join(d, f + '.h5'), '-o', out], check=True); sys.exit(0 if os.path.getsize(out) > 20000 else 1)"
      ${corr_smoke} ${figure} ${PROJECT_SOURCE_DIR}/analysis/plot/gran-plot)
  set_tests_properties(${figure}_plot_smoke PROPERTIES FIXTURES_REQUIRED corr_smoke_${figure})
endforeach()

# End to end on a real gran-sim run: elastic disks at nu = 0.5, N = 1000, 40 frames 2 sigma/v0
# apart (about 14 collisions per particle between frames, so frames are independent), every
# collision logged (~3e5). The run takes a few seconds; the checks are in the gtest.
if(TARGET gran-sim)
  set(corr_elastic_run ${CMAKE_CURRENT_BINARY_DIR}/corr_elastic_run.h5)
  add_test(NAME corr_elastic_run
    COMMAND $<TARGET_FILE:gran-sim> --particles 1000 --packing 0.5 --restitution elastic
      --forcing none --frames 42 --frame-interval 2.0 --equilibrate 20 --seed 11
      --collision-log all --quiet -o ${corr_elastic_run})
  set_tests_properties(corr_elastic_run PROPERTIES FIXTURES_SETUP corr_elastic)
  add_executable(corr_elastic_e2e_test corr_elastic_e2e_test.cpp)
  target_link_libraries(corr_elastic_e2e_test PRIVATE gran::analysis ${HDF5_C_LIBRARIES}
    GTest::gtest_main gran::warnings gran::tuning)
  target_include_directories(corr_elastic_e2e_test SYSTEM PRIVATE ${HDF5_C_INCLUDE_DIRS})
  target_compile_definitions(corr_elastic_e2e_test PRIVATE GRAN_ELASTIC_RUN="${corr_elastic_run}")
  gtest_discover_tests(corr_elastic_e2e_test DISCOVERY_TIMEOUT 60
    PROPERTIES FIXTURES_REQUIRED corr_elastic)
endif()
