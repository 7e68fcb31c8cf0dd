# gran::sim and gran-sim: the event-driven engine. The heat baths and parabolic flights add their
# sources to gran_sim.

add_library(gran_sim
  src/cell_grid.cpp
  src/engine.cpp
  src/forcing_factory.cpp
  src/initial_state.cpp
  src/restitution.cpp
  src/simulation.cpp
)
add_library(gran::sim ALIAS gran_sim)
target_include_directories(gran_sim PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(gran_sim
  PUBLIC gran::formats Eigen3::Eigen
  PRIVATE gran::warnings gran::tuning)
# sqrt as the bare instruction, without the errno check and call after it, in the neighbour
# scan (the engine never reads errno; results are unchanged: sqrt is correctly rounded).
set_source_files_properties(src/engine.cpp PROPERTIES COMPILE_OPTIONS -fno-math-errno)

add_executable(gran-sim app/gran_sim.cpp)
target_link_libraries(gran-sim PRIVATE gran::sim CLI11::CLI11 gran::warnings gran::tuning)
install(TARGETS gran-sim RUNTIME DESTINATION bin)

# Heat baths and parabolic flights.
target_sources(gran_sim PRIVATE
  src/accelerated_bath.cpp
  src/engine_accelerated.cpp
  src/simulation_accelerated.cpp
  src/boltzmann_bath.cpp
  src/kick_calibration.cpp
  src/parabolic_contact.cpp
  src/steady_state.cpp
  src/temperature_report.cpp
  src/white_noise_bath.cpp
  src/white_noise_calibration.cpp
)

if(GRAN_BUILD_BENCHMARKS)
  # Prints collisions/s, bytes/particle and output cost; `cmake --build --preset release
  # --target sim-bench` runs it.
  add_executable(gran-sim-bench bench/sim_bench.cpp)
  target_link_libraries(gran-sim-bench PRIVATE gran::sim gran::warnings gran::tuning)
  add_custom_target(sim-bench COMMAND gran-sim-bench USES_TERMINAL
    COMMENT "gran-sim engine benchmark (nu = 0.5, N = 1762 .. 112768)")
  # The three heat baths at N = 1762 and 112768; sim-bench runs it too.
  add_executable(gran-bench-forcing bench/forcing_bench.cpp)
  target_link_libraries(gran-bench-forcing PRIVATE gran::sim gran::warnings gran::tuning)
  add_custom_target(forcing-bench COMMAND gran-bench-forcing USES_TERMINAL
    COMMENT "heat-bath benchmark (white noise, Boltzmann, accelerated; nu = 0.5)")
  add_dependencies(sim-bench forcing-bench)
endif()

# The run driver: checkpoint codec, --resume option merge, the option table (CLI11) it shares
# with gran-sim, and what gran-sim reports.
target_sources(gran_sim PRIVATE
  src/checkpoint.cpp
  src/driver.cpp
  src/resume.cpp
  src/run_estimate.cpp
  src/run_report.cpp
)
target_link_libraries(gran_sim PUBLIC CLI11::CLI11)
