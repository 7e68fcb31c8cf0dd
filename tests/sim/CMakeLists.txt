# Tests of gran::sim. Each physics check runs in well under a minute in Release.

add_executable(test_sim_kernels test_sim_kernels.cpp)
target_link_libraries(test_sim_kernels PRIVATE gran::sim GTest::gtest_main gran::warnings
  gran::tuning)
gtest_discover_tests(test_sim_kernels DISCOVERY_TIMEOUT 30)

add_executable(test_sim_elastic test_sim_elastic.cpp)
target_link_libraries(test_sim_elastic PRIVATE gran::sim GTest::gtest_main gran::warnings
  gran::tuning)
gtest_discover_tests(test_sim_elastic DISCOVERY_TIMEOUT 30 PROPERTIES TIMEOUT 120)

add_executable(test_sim_cooling test_sim_cooling.cpp)
target_link_libraries(test_sim_cooling PRIVATE gran::sim GTest::gtest_main gran::warnings
  gran::tuning)
gtest_discover_tests(test_sim_cooling DISCOVERY_TIMEOUT 30 PROPERTIES TIMEOUT 120)

add_executable(test_sim_run test_sim_run.cpp)
target_link_libraries(test_sim_run PRIVATE gran::formats GTest::gtest_main gran::warnings
  gran::tuning)
target_compile_definitions(test_sim_run PRIVATE GRAN_SIM_EXE="$<TARGET_FILE:gran-sim>")
add_dependencies(test_sim_run gran-sim)
gtest_discover_tests(test_sim_run DISCOVERY_TIMEOUT 30 PROPERTIES TIMEOUT 120)

# Heat baths and parabolic flights.
foreach(name parabolic_contact forcing_baths forcing_calibration forcing_engine forcing_runs)
  add_executable(test_${name} test_${name}.cpp)
  target_link_libraries(test_${name} PRIVATE gran::sim GTest::gtest_main gran::warnings
    gran::tuning)
  gtest_discover_tests(test_${name} DISCOVERY_TIMEOUT 30 PROPERTIES TIMEOUT 300)
endforeach()

# The run driver: checkpoint codec, --resume option merge, gran-sim's parameters.
foreach(name sim_checkpoint sim_resume)
  add_executable(test_${name} test_${name}.cpp)
  target_link_libraries(test_${name} PRIVATE gran::sim GTest::gtest_main gran::warnings
    gran::tuning)
  gtest_discover_tests(test_${name} DISCOVERY_TIMEOUT 30)
endforeach()
# gran-sim's parameters, and one writer per output, run like test_sim_run's cases.
target_sources(test_sim_run PRIVATE test_sim_cli.cpp test_sim_output.cpp test_sim_collision_log.cpp)

# h5repack and --resume: the MDAnalysis view stays consistent with the frames.
add_test(NAME sim.h5repack_resume
  COMMAND ${GRAN_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/h5repack_resume.py
    --bin ${PROJECT_BINARY_DIR}/bin --out ${CMAKE_CURRENT_BINARY_DIR}/h5repack_resume)
set_tests_properties(sim.h5repack_resume PROPERTIES TIMEOUT 300)
