// gran-sim-bench: collisions per second, memory per particle and the cost of output of the
// event-driven engine at nu = 0.5, elastic and paper restitution, N = 1762 * 4^k. Prints
// figures; asserts nothing. Usage: gran-sim-bench [collisions per particle] [N ...]; without a
// count (or with 0), max(40 per particle, 4e6 in all) are timed, so that the small systems run
// long enough (about a second) to measure. Rates are per CPU second of this process
// (std::clock) and per wall second.

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <numbers>
#include <string>
#include <vector>

#include "gran/formats/observables.hpp"
#include "gran/formats/trajectory_writer.hpp"
#include "gran/sim/engine.hpp"
#include "gran/sim/initial_state.hpp"
#include "gran/sim/motion.hpp"

namespace {

using namespace gran::sim;

struct Timer {
  std::clock_t cpu = std::clock();
  std::chrono::steady_clock::time_point wall = std::chrono::steady_clock::now();
  [[nodiscard]] double cpu_seconds() const {
    return static_cast<double>(std::clock() - cpu) / CLOCKS_PER_SEC;
  }
  [[nodiscard]] double wall_seconds() const {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - wall).count();
  }
};

void bench(std::size_t n, const Restitution& restitution, const char* label, double per_particle) {
  const double box = std::sqrt(static_cast<double>(n) * std::numbers::pi / (4.0 * 0.5));
  Rng rng(1, RngStream::initial_state);
  InitialState lattice = make_lattice_state(n, box, 1.0, rng);
  EngineSetup setup;
  setup.box = box;
  setup.restitution = restitution;
  setup.position = std::move(lattice.position);
  setup.velocity = std::move(lattice.velocity);
  NoForcing forcing;
  Engine<Ballistic> engine(setup, forcing);
  engine.run_collisions(static_cast<std::int64_t>(10 * n));  // melt the lattice

  const EngineStatistics before = engine.statistics();
  const auto count = per_particle > 0.0
                         ? static_cast<std::int64_t>(per_particle * static_cast<double>(n) / 2.0)
                         : std::max<std::int64_t>(20 * static_cast<std::int64_t>(n), 4'000'000);
  const Timer timer;
  engine.run_collisions(count);
  const double cpu = timer.cpu_seconds();
  const double wall = timer.wall_seconds();
  const EngineStatistics after = engine.statistics();
  const auto collisions = static_cast<double>(after.collisions - before.collisions);

  // Output per frame: synchronise + rebuild (run_until(0)), then frame fill + H5MD write.
  const std::filesystem::path file = std::filesystem::temp_directory_path() /
                                     ("gran_sim_bench_" + std::to_string(::getpid()) + ".h5");
  gran::formats::TrajectoryHeader header;
  header.particle_count = n;
  for (const auto& s : gran::formats::observables::all) {
    header.observables.push_back(
        {std::string(s.name), std::string(s.unit), std::string(s.meaning)});
  }
  header.checkpoint_words = 7;
  double sync_seconds = 0.0, write_seconds = 0.0;
  {
    auto writer = gran::formats::TrajectoryWriter::create(file, header);
    const std::vector<double> values(gran::formats::observables::all.size(), 0.0);
    const std::vector<std::uint64_t> words(7, 0);
    gran::formats::Frame frame;
    constexpr int frames = 10;
    for (int f = 0; f < frames; ++f) {
      const Timer sync;
      engine.run_until(0.0);
      sync_seconds += sync.wall_seconds() / frames;
      const Timer write;
      engine.fill_frame(frame);
      frame.step = f;
      frame.time = f;
      writer.write_frame(frame, values, words);
      write_seconds += write.wall_seconds() / frames;
    }
  }
  std::filesystem::remove(file);

  std::printf(
      "%-7s N=%7zu  %.3g coll/s (CPU), %.3g coll/s (wall)  %.1f bytes/particle  "
      "crossings/coll %.3f  stale/coll %.3f  sync %.2f ms/frame  write %.2f ms/frame "
      "(= %.0f collisions)\n",
      label, n, collisions / cpu, collisions / wall,
      static_cast<double>(engine.memory_bytes()) / static_cast<double>(n),
      static_cast<double>(after.cell_crossings - before.cell_crossings) / collisions,
      static_cast<double>(after.stale_events - before.stale_events) / collisions,
      1e3 * sync_seconds, 1e3 * write_seconds, (sync_seconds + write_seconds) * collisions / cpu);
  std::fflush(stdout);
}

}  // namespace

int main(int argc, char** argv) {
  const double per_particle = argc > 1 ? std::stod(argv[1]) : 0.0;  // 0: automatic
  std::vector<std::size_t> sizes;
  for (int k = 2; k < argc; ++k) sizes.push_back(static_cast<std::size_t>(std::stoul(argv[k])));
  if (sizes.empty()) sizes = {1762, 7048, 28192, 112768};
  if (per_particle > 0.0) {
    std::printf("gran-sim-bench: nu = 0.5, %g collisions per particle timed, single thread\n",
                per_particle);
  } else {
    std::printf(
        "gran-sim-bench: nu = 0.5, max(40 per particle, 4e6) collisions timed, single "
        "thread\n");
  }
  for (const std::size_t n : sizes) {
    bench(n, Restitution(), "elastic", per_particle);
    bench(n, Restitution(RestitutionModel::paper, 0.7, 0.75, 1.0), "paper", per_particle);
  }
  return 0;
}
