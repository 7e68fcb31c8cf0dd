// gran-sim-bench: collisions per second, memory per particle and the cost of output of the
// event-driven engine at nu = 0.5, elastic and paper restitution, N = 1762 * 4^k. Prints
// figures; asserts nothing. Usage: gran-sim-bench [collisions per particle, default 40]
// [N ...]. Each gas is melted from a lattice (20 collisions per particle, untimed), then run
// for the given collisions per particle, from fresh gases until 4e6 collisions are timed (about
// a second). Rates are per CPU second of this process (std::clock) and per wall second.
// GRAN_LOOK_AHEAD=on|off forces the engine's look-ahead (default: automatic, on above
// N = 16384), to re-measure where it pays on another machine.

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <memory>
#include <numbers>
#include <stdexcept>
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

/// The engine's look-ahead as GRAN_LOOK_AHEAD asks: on, off, or unset/auto for automatic.
LookAhead look_ahead_from_environment() {
  const char* value = std::getenv("GRAN_LOOK_AHEAD");
  const std::string mode = value == nullptr ? "auto" : value;
  if (mode == "on") return LookAhead::on;
  if (mode == "off") return LookAhead::off;
  if (mode == "auto") return LookAhead::automatic;
  throw std::invalid_argument("GRAN_LOOK_AHEAD: expected on, off or auto, found '" + mode + "'");
}

/// A melted gas of n disks at nu = 0.5 (lattice start, T0 = 1, 20 collisions per particle).
std::unique_ptr<Engine<Ballistic>> melted_gas(std::size_t n, const Restitution& restitution,
                                              Forcing& forcing, std::uint64_t seed,
                                              LookAhead look_ahead) {
  const double box = std::sqrt(static_cast<double>(n) * std::numbers::pi / (4.0 * 0.5));
  Rng rng(seed, RngStream::initial_state);
  InitialState lattice = make_lattice_state(n, box, 1.0, rng);
  EngineSetup setup;
  setup.box = box;
  setup.restitution = restitution;
  setup.position = std::move(lattice.position);
  setup.velocity = std::move(lattice.velocity);
  setup.look_ahead = look_ahead;
  auto engine = std::make_unique<Engine<Ballistic>>(setup, forcing);
  engine->run_collisions(static_cast<std::int64_t>(10 * n));
  return engine;
}

void bench(std::size_t n, const Restitution& restitution, const char* label, double per_particle,
           LookAhead look_ahead) {
  // Timed: per_particle collisions per particle after melting, repeated from fresh gases until
  // 4e6 collisions are timed (an undriven inelastic gas cools and clusters, so a single long
  // run would measure a different state for every N).
  const auto count = static_cast<std::int64_t>(per_particle * static_cast<double>(n) / 2.0);
  const std::int64_t repeats = std::max<std::int64_t>(1, (4'000'000 + count - 1) / count);
  NoForcing forcing;
  std::unique_ptr<Engine<Ballistic>> engine;
  double cpu = 0.0, wall = 0.0, collisions = 0.0, crossings = 0.0, stale = 0.0;
  for (std::int64_t r = 0; r < repeats; ++r) {
    engine = melted_gas(n, restitution, forcing, static_cast<std::uint64_t>(1 + r), look_ahead);
    const EngineStatistics before = engine->statistics();
    const Timer timer;
    engine->run_collisions(count);
    cpu += timer.cpu_seconds();
    wall += timer.wall_seconds();
    const EngineStatistics after = engine->statistics();
    collisions += static_cast<double>(after.collisions - before.collisions);
    crossings += static_cast<double>(after.cell_crossings - before.cell_crossings);
    stale += static_cast<double>(after.stale_events - before.stale_events);
  }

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
  double sync_seconds = 0.0, write_seconds = 0.0, first_seconds = 0.0;
  {
    auto writer = gran::formats::TrajectoryWriter::create(file, header);
    const std::vector<double> values(gran::formats::observables::all.size(), 0.0);
    const std::vector<std::uint64_t> words(7, 0);
    gran::formats::Frame frame;
    // Frame 0 is timed on its own: it also moves the new file into place once.
    constexpr int frames = 10;
    for (int f = 0; f <= frames; ++f) {
      const Timer sync;
      engine->run_until(0.0);
      if (f > 0) sync_seconds += sync.wall_seconds() / frames;
      const Timer write;
      engine->fill_frame(frame);
      frame.step = f;
      frame.time = f;
      writer.write_frame(frame, values, words);
      (f > 0 ? write_seconds : first_seconds) += write.wall_seconds() / (f > 0 ? frames : 1);
    }
  }
  std::filesystem::remove(file);

  std::printf(
      "%-7s N=%7zu  %.3g coll/s (CPU), %.3g coll/s (wall)  %.1f bytes/particle  "
      "crossings/coll %.3f  stale/coll %.3f  sync %.2f ms/frame  write %.2f ms/frame "
      "(= %.0f collisions), frame 0 %.2f ms\n",
      label, n, collisions / cpu, collisions / wall,
      static_cast<double>(engine->memory_bytes()) / static_cast<double>(n), crossings / collisions,
      stale / collisions, 1e3 * sync_seconds, 1e3 * write_seconds,
      (sync_seconds + write_seconds) * collisions / cpu, 1e3 * first_seconds);
  std::fflush(stdout);
}

}  // namespace

int main(int argc, char** argv) {
  double per_particle = 40.0;
  std::vector<std::size_t> sizes;
  try {
    if (argc > 1) per_particle = std::stod(argv[1]);
    for (int k = 2; k < argc; ++k) {
      const long long n = std::stoll(argv[k]);
      if (n < 16) throw std::invalid_argument(argv[k]);
      sizes.push_back(static_cast<std::size_t>(n));
    }
  } catch (const std::logic_error&) {
    per_particle = -1.0;
  }
  if (!(per_particle > 0.0)) {
    std::fprintf(stderr,
                 "gran-sim-bench: usage: gran-sim-bench [collisions per particle > 0] [N >= 16 "
                 "...]\n");
    return 2;
  }
  if (sizes.empty()) sizes = {1762, 7048, 28192, 112768};
  LookAhead look_ahead = LookAhead::automatic;
  try {
    look_ahead = look_ahead_from_environment();
  } catch (const std::invalid_argument& e) {
    std::fprintf(stderr, "gran-sim-bench: %s\n", e.what());
    return 2;
  }
  std::printf(
      "gran-sim-bench: nu = 0.5, %g collisions per particle after melting, from fresh gases until "
      "4e6 are timed; single thread; look-ahead %s\n",
      per_particle,
      look_ahead == LookAhead::on    ? "on"
      : look_ahead == LookAhead::off ? "off"
                                     : "auto (on for N > 16384)");
  for (const std::size_t n : sizes) {
    bench(n, Restitution(), "elastic", per_particle, look_ahead);
    bench(n, Restitution(RestitutionModel::paper, 0.7, 0.75, 1.0), "paper", per_particle,
          look_ahead);
  }
  return 0;
}
