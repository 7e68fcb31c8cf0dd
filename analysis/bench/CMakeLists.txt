# Benchmarks: print figures, assert nothing. Run: build/release/bin/corr_bench
#   --script analysis/bench/corr_bench_numpy.py
add_executable(corr_bench corr_bench.cpp)
target_link_libraries(corr_bench PRIVATE gran::analysis gran::warnings gran::tuning)

# vortex: seconds per frame of the flow field at N = 112768.
find_package(benchmark REQUIRED)
add_executable(bench_flow_field bench_flow_field.cpp)
target_link_libraries(bench_flow_field PRIVATE gran::analysis benchmark::benchmark
  gran::warnings gran::tuning)

# structure: seconds per frame of the velocity structure factors at N = 112768, k_max = 2 pi,
# against a numpy direct sum in the same run. Run: build/release/analysis/bench/structure_bench
#   --script analysis/bench/structure_bench_numpy.py
add_executable(structure_bench structure_bench.cpp)
target_link_libraries(structure_bench PRIVATE gran::analysis gran::warnings gran::tuning)
