# Benchmarks: print figures, assert nothing. Run: build/release/analysis/bench/corr_bench
#   --script analysis/bench/corr_bench_numpy.py
add_executable(corr_bench corr_bench.cpp)
target_link_libraries(corr_bench PRIVATE gran::analysis gran::warnings gran::tuning)
