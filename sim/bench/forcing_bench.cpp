// Collisions per second of the event-driven engine driven by each heat bath, at nu = 0.5 with
// the paper's restitution, for N = 1762 and 112768. Prints figures; asserts nothing.
//
//   gran-bench-forcing [--quick] [--paired] [--particles N] [BATH ...]
//       BATH: none white-noise boltzmann accelerated (default: all four)
//       --particles N: that N alone (N >= 100), instead of N = 1762 and 112768
//       --paired: also the look-ahead's speed-up, on against off in one run (compare_look_ahead)
//
// Each case (paper restitution; the undriven reference is elastic): lattice start at the bath's
// rough steady temperature, 10 collisions per particle to melt and settle (untimed), then a timed
// run of max(2e6, 20 N) collisions (a quarter of that for the accelerated bath, whose quartic
// contact times cost more) on one thread, timed in process CPU time.

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <memory>
#include <numbers>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "gran/sim/accelerated_bath.hpp"
#include "gran/sim/accelerated_motion.hpp"
#include "gran/sim/boltzmann_bath.hpp"
#include "gran/sim/engine.hpp"
#include "gran/sim/initial_state.hpp"
#include "gran/sim/motion.hpp"
#include "gran/sim/white_noise_bath.hpp"

namespace {

using namespace gran::sim;

struct Result {
  double collisions_per_second;
  double bytes_per_particle;
  double temperature;
  double stale_per_collision;      ///< events popped for a partner that has changed since
  double crossings_per_collision;  ///< cell-wall crossings
};

/// The --paired figure: the look-ahead's speed-up within one run. Slices of max(5e5, 10 N)
/// collisions alternate with it on and off in the order on, off, off, on, on, off, ... (so
/// neither always follows the other), timed in CPU time; each neighbouring pair gives a
/// ratio. The other tenants of this shared host swing single figures by up to 2x from minute
/// to minute, but little from one slice to the next: the median ratio is the figure to quote.
template <class Motion>
void compare_look_ahead(Engine<Motion>& engine, std::size_t n) {
  constexpr int pairs = 6;
  const std::int64_t slice = std::max<std::int64_t>(500000, 10 * static_cast<std::int64_t>(n));
  std::vector<double> on, off, ratio;
  for (int s = 0; s < 2 * pairs; ++s) {
    const bool look_ahead = (s + s / 2) % 2 == 0;
    engine.set_look_ahead(look_ahead ? LookAhead::on : LookAhead::off);
    const std::clock_t start = std::clock();
    engine.run_collisions(slice);
    const double rate =
        static_cast<double>(slice) * CLOCKS_PER_SEC / static_cast<double>(std::clock() - start);
    (look_ahead ? on : off).push_back(rate);
    if (s % 2 == 1) ratio.push_back(on.back() / off.back());
  }
  engine.set_look_ahead(LookAhead::automatic);
  const auto median = [](std::vector<double> v) {
    std::sort(v.begin(), v.end());
    return v.size() % 2 == 1 ? v[v.size() / 2] : 0.5 * (v[v.size() / 2 - 1] + v[v.size() / 2]);
  };
  std::printf(
      "  paired, %d x 2 slices of %lld collisions: look-ahead on %.3g, off %.3g "
      "collisions/s (medians); speed-up on/off median %.3f (range %.3f-%.3f)\n",
      pairs, static_cast<long long>(slice), median(on), median(off), median(ratio),
      *std::min_element(ratio.begin(), ratio.end()), *std::max_element(ratio.begin(), ratio.end()));
  std::fflush(stdout);
}

template <class Motion>
Result measure(Forcing& bath, std::size_t n, double t0, std::int64_t collisions, bool paired,
               RestitutionModel model = RestitutionModel::paper) {
  const double box = std::sqrt(static_cast<double>(n) * std::numbers::pi / 4.0 / 0.5);
  Rng rng(2026, RngStream::initial_state);
  InitialState initial = make_lattice_state(n, box, t0, rng);
  EngineSetup setup;
  setup.box = box;
  setup.restitution = Restitution(model, 0.7, 0.75, 1.0);
  setup.position = std::move(initial.position);
  setup.velocity = std::move(initial.velocity);
  setup.forcing_rng = Rng(2026, RngStream::forcing).state();
  Engine<Motion> engine(std::move(setup), bath);
  engine.start_forcing();
  engine.run_collisions(static_cast<std::int64_t>(10 * n));
  engine.reset_tally();
  // CPU time of this process: on the shared 2-core machine wall time measures the neighbours.
  if (paired) compare_look_ahead(engine, n);
  const EngineStatistics before = engine.statistics();
  const std::clock_t start = std::clock();
  engine.run_collisions(collisions);
  const double seconds = static_cast<double>(std::clock() - start) / CLOCKS_PER_SEC;
  const EngineStatistics after = engine.statistics();
  const IntervalTally& tally = engine.tally();
  const auto per_collision = [&](std::int64_t count) {
    return static_cast<double>(count) / static_cast<double>(collisions);
  };
  return {static_cast<double>(collisions) / seconds,
          static_cast<double>(engine.memory_bytes()) / static_cast<double>(n),
          tally.thermal_energy_integral / tally.duration / static_cast<double>(n),
          per_collision(after.stale_events - before.stale_events),
          per_collision(after.cell_crossings - before.cell_crossings)};
}

void print(const char* bath, std::size_t n, const Result& r) {
  std::printf(
      "%-12s N = %6zu  %9.3g collisions/s  %5.0f bytes/particle  mean T = %.3g  "
      "stale/coll %.2f  crossings/coll %.2f\n",
      bath, n, r.collisions_per_second, r.bytes_per_particle, r.temperature, r.stale_per_collision,
      r.crossings_per_collision);
  std::fflush(stdout);
}

}  // namespace

int main(int argc, char** argv) {
  bool quick = false;
  bool paired = false;
  std::vector<std::size_t> sizes{1762, 112768};
  std::vector<std::string_view> baths;
  for (int k = 1; k < argc; ++k) {
    const std::string_view arg = argv[k];
    if (arg == "--quick") {
      quick = true;
    } else if (arg == "--paired") {
      paired = true;
    } else if (arg == "--particles") {
      char* end = nullptr;
      const long long n = k + 1 < argc ? std::strtoll(argv[k + 1], &end, 10) : 0;
      if (k + 1 >= argc || *end != '\0' || n < 100 || n > 100000000) {
        std::fprintf(stderr,
                     "gran-bench-forcing: --particles: expected a particle count from 100 to "
                     "1e8, found '%s'\n",
                     k + 1 < argc ? argv[k + 1] : "");
        return 2;
      }
      sizes = {static_cast<std::size_t>(n)};
      ++k;
    } else if (arg == "none" || arg == "white-noise" || arg == "boltzmann" ||
               arg == "accelerated") {
      baths.push_back(arg);
    } else {
      std::fprintf(stderr,
                   "gran-bench-forcing: unknown argument '%s' (expected --quick, --paired, "
                   "--particles N or a bath: none, "
                   "white-noise, boltzmann, accelerated)\n",
                   argv[k]);
      return 2;
    }
  }
  const auto wanted = [&](std::string_view bath) {
    return baths.empty() || std::find(baths.begin(), baths.end(), bath) != baths.end();
  };
  for (const std::size_t n : sizes) {
    const std::int64_t base =
        quick ? 200000 : std::max<std::int64_t>(2000000, 20 * static_cast<std::int64_t>(n));
    if (wanted("none")) {
      NoForcing bath;  // the undriven elastic engine, for comparison
      print("none/elastic", n,
            measure<Ballistic>(bath, n, 2.3, base, paired, RestitutionModel::elastic));
    }
    if (wanted("white-noise")) {
      WhiteNoiseBath bath(1.0);  // steady T ~ 2.3
      print("white-noise", n, measure<Ballistic>(bath, n, 2.3, base, paired));
    }
    if (wanted("boltzmann")) {
      BoltzmannBath bath(1, 1.0);
      print("boltzmann", n, measure<Ballistic>(bath, n, 0.5, base, paired));
    }
    if (wanted("accelerated")) {
      AcceleratedBath bath(1.0);  // steady T ~ 0.3
      print("accelerated", n, measure<Accelerated>(bath, n, 0.3, base / 4, paired));
    }
  }
  return 0;
}
