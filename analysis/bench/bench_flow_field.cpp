// Seconds per frame of the co-moving flow field (gran-analyze vortex) at the paper's largest
// size, N = 112768 in L = 420.8 (nu = 0.5), on synthetic frames (uniform random positions at
// that density, Gaussian velocities): the cost depends on the density and the grid only.
// Grids: "20 sigma" = --extent 10 (a 20 sigma wide grid, the figure) and --extent 20
// (40 sigma wide), bin 1 and 0.5 sigma. Target: at most 0.15 s per frame for the 20 sigma
// grid on one core (threads:1); the sums are the same for any thread count.

#include <benchmark/benchmark.h>

#include <random>

#include "gran/analysis/flow_field.hpp"
#include "gran/analysis/vortex_structure.hpp"

namespace {

const gran::formats::Frame& paper_frame() {
  static const gran::formats::Frame frame = [] {
    std::mt19937_64 rng(42);
    const double box = 420.8;
    std::uniform_real_distribution<double> where(0.0, box);
    std::normal_distribution<double> gauss(0.0, 1.0);
    gran::formats::Frame f;
    f.box = {box, box};
    for (int i = 0; i < 112768; ++i) {
      f.position.emplace_back(where(rng), where(rng));
      f.velocity.emplace_back(gauss(rng), gauss(rng));
    }
    return f;
  }();
  return frame;
}

void flow_field_per_frame(benchmark::State& state) {
  const double extent = static_cast<double>(state.range(0));
  const double bin = 1.0 / static_cast<double>(state.range(1));
  gran::analysis::FlowField field(
      {.extent = extent, .bin = bin, .threads = static_cast<std::size_t>(state.range(2))});
  const auto& frame = paper_frame();
  for (auto _ : state) {
    field.accumulate(frame);
    benchmark::DoNotOptimize(field.frame_sums().back().count.data());
    field.reset();
  }
  state.counters["seconds_per_frame"] =
      benchmark::Counter(static_cast<double>(state.iterations()),
                         benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
  // Neighbours binned per second: centres x grid area x number density.
  const double grid_width = 2.0 * field.grid().half_width();
  state.counters["binned_per_second"] =
      benchmark::Counter(static_cast<double>(state.iterations()) * 112768.0 * grid_width *
                             grid_width * (112768.0 / (420.8 * 420.8)),
                         benchmark::Counter::kIsRate);
}
BENCHMARK(flow_field_per_frame)
    ->ArgNames({"extent", "bins_per_sigma", "threads"})
    ->Args({10, 1, 1})
    ->Args({10, 2, 1})
    ->Args({20, 1, 1})
    ->Args({10, 1, 2})
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond)
    ->MinTime(2.0);

void derived_fields(benchmark::State& state) {
  gran::analysis::FlowField field({.extent = 20.0, .bin = 0.25});
  std::vector<double> ux(field.grid().bins(), 0.01);
  std::vector<double> uy(field.grid().bins(), -0.02);
  for (auto _ : state) {
    auto v = gran::analysis::vortex_structure(field.grid(), ux, uy);
    benchmark::DoNotOptimize(v.stream_function.data());
  }
}
BENCHMARK(derived_fields)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
