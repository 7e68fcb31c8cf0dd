# gran::analysis: kernels that take plain frames (gran::formats::Frame) and compute what the
# paper measures. gran-analyze: the thin CLI over them.

add_library(gran_analysis
  src/block_average.cpp
  src/compute.cpp
  src/memory_budget.cpp
  src/frame_range.cpp
  src/fit_range.cpp
  src/log_fit.cpp
  src/pressure.cpp
  src/pressure_report.cpp
  src/pressure_run.cpp
  src/correlation_exact.cpp
  src/correlation_fft.cpp
  src/velocity_correlation.cpp
  src/structure_factor.cpp
  src/structure_factor_gridded.cpp
  src/structure_factor_hankel.cpp
  src/structure_factor_table.cpp
  src/structure_run.cpp
  src/current_correlation.cpp
  src/viscosity_fit.cpp
  src/currents_run.cpp
  src/frame_interval.cpp
  src/collision_distribution.cpp
  src/output_path.cpp
  src/provenance.cpp
  src/trajectory_pass.cpp
  src/info.cpp
  src/corr_run.cpp
  src/collisions_run.cpp
  src/flow_field.cpp
  src/flow_field_state.cpp
  src/flow_field_kernel.cpp
  src/vortex_structure.cpp
  src/snapshot.cpp
  src/snapshot_keys.cpp
  src/snapshot_run.cpp
  src/movie_encoder.cpp
  src/movie_run.cpp
  src/vortex_run.cpp
)
add_library(gran::analysis ALIAS gran_analysis)
target_include_directories(gran_analysis PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(gran_analysis
  PUBLIC gran::formats Eigen3::Eigen
  PRIVATE PkgConfig::FFTW3 PkgConfig::CAIRO GSL::gsl Threads::Threads gran::warnings gran::tuning)

add_executable(gran-analyze
  app/gran_analyze.cpp
  app/info_command.cpp
  app/validate_command.cpp
  app/pressure_command.cpp
  app/corr_command.cpp
  app/structure_command.cpp
  app/currents_command.cpp
  app/collisions_command.cpp
  app/snapshot_command.cpp
  app/repack_command.cpp
  app/movie_command.cpp
  app/merge_command.cpp
  app/vortex_command.cpp
)
target_link_libraries(gran-analyze PRIVATE gran::analysis CLI11::CLI11 gran::warnings gran::tuning)

install(TARGETS gran-analyze RUNTIME DESTINATION bin)
install(PROGRAMS plot/gran-plot DESTINATION bin)
install(DIRECTORY plot/gran_plot DESTINATION share/gran PATTERN __pycache__ EXCLUDE)
# Links in <build>/bin so the build tree works like an install (the scripts find their Python
# packages through the link target).
file(CREATE_LINK ${CMAKE_CURRENT_SOURCE_DIR}/plot/gran-plot ${PROJECT_BINARY_DIR}/bin/gran-plot
  SYMBOLIC)

if(GRAN_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()
file(CREATE_LINK ${CMAKE_CURRENT_SOURCE_DIR}/pipeline/gran-paper
  ${PROJECT_BINARY_DIR}/bin/gran-paper SYMBOLIC)
install(PROGRAMS pipeline/gran-paper DESTINATION bin)
