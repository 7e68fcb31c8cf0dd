#include "gran/sim/white_noise_calibration.hpp"

#include <algorithm>
#include <cstdio>
#include <limits>
#include <stdexcept>
#include <string>
#include <utility>

#include "gran/sim/engine.hpp"
#include "gran/sim/initial_state.hpp"
#include "gran/sim/motion.hpp"
#include "gran/sim/random.hpp"
#include "gran/sim/steady_state.hpp"
#include "gran/sim/white_noise_bath.hpp"

namespace gran::sim {

CalibrationRun white_noise_steady_temperature(const WhiteNoiseCalibrationConfig& config,
                                              double kick, int run) {
  // A seed of its own per run: the golden-ratio increment of splitmix64 times (run + 1).
  constexpr std::uint64_t golden = 0x9E3779B97F4A7C15;
  std::uint64_t mixed = config.seed ^ (golden * static_cast<std::uint64_t>(run + 1));
  const std::uint64_t run_seed = Rng::splitmix64(mixed);
  Rng lattice_rng(run_seed, RngStream::initial_state);
  InitialState initial =
      make_lattice_state(config.particles, config.box, config.target_temperature, lattice_rng);
  EngineSetup setup;
  setup.box = config.box;
  setup.restitution = config.restitution;
  setup.position = std::move(initial.position);
  setup.velocity = std::move(initial.velocity);
  setup.forcing_rng = Rng(run_seed, RngStream::forcing).state();
  WhiteNoiseBath bath(kick, config.remove_drift);
  Engine<Ballistic> engine(std::move(setup), bath);
  engine.start_forcing();

  const auto n = static_cast<std::int64_t>(config.particles);
  engine.run_collisions(config.equilibrate * n / 2);
  SteadyStateDetector detector;
  const std::int64_t per_frame = std::max<std::int64_t>(1, config.measure * n / 2 / config.frames);
  for (int f = 0; f < config.frames; ++f) {
    if (config.interrupt != nullptr && *config.interrupt != 0) {
      return {kick, std::numeric_limits<double>::quiet_NaN(), 0.0};  // stops calibrate_kick
    }
    engine.reset_tally();
    engine.run_collisions(per_frame);
    const IntervalTally& tally = engine.tally();
    detector.accumulate(tally.thermal_energy_integral / tally.duration /
                        static_cast<double>(config.particles));
  }
  const SteadyState steady = detector.result();
  return {kick, steady.mean, steady.error};
}

KickCalibration calibrate_white_noise_kick(
    const WhiteNoiseCalibrationConfig& config,
    const std::function<void(int, const CalibrationRun&)>& on_run) {
  if (config.particles < 4) {
    throw std::invalid_argument("--forcing white-noise: needs at least 4 particles");
  }
  if (config.frames < 20) {
    throw std::invalid_argument("calibration: needs at least 20 frames per run");
  }
  if (config.equilibrate < 0 || config.measure < 1) {
    throw std::invalid_argument("calibration: collision counts must be positive");
  }
  const Restitution& e = config.restitution;
  const double initial =
      mean_field_kick(config.target_temperature, [&e](double u) { return e(u); });
  int run = 0;
  return calibrate_kick(
      config.target_temperature, config.tolerance, initial,
      [&](double kick) {
        const CalibrationRun measured = white_noise_steady_temperature(config, kick, run);
        if (on_run) on_run(run, measured);
        ++run;
        return measured;
      },
      config.max_runs);
}

ForcingConfig resolve_white_noise_kick(ForcingConfig forcing, std::size_t particles, double box,
                                       const Restitution& restitution, std::uint64_t seed,
                                       const std::function<void(const std::string&)>& log,
                                       const volatile std::sig_atomic_t* interrupt) {
  if (forcing.model != "white-noise" || forcing.kick != 0.0 ||
      !(forcing.target_temperature > 0.0)) {
    return forcing;
  }
  WhiteNoiseCalibrationConfig config;
  config.particles = particles;
  config.box = box;
  config.restitution = restitution;
  config.remove_drift = forcing.remove_drift;
  config.seed = seed;
  config.target_temperature = forcing.target_temperature;
  config.interrupt = interrupt;
  char line[200];
  const auto report_run = [&](int run, const CalibrationRun& measured) {
    if (!log || !(measured.temperature > 0.0)) return;
    std::snprintf(line, sizeof line,
                  "calibration run %d: kick dv = %.6g, steady T = %.6g +- %.2g (target %.6g)",
                  run + 1, measured.kick, measured.temperature, measured.error,
                  config.target_temperature);
    log(line);
  };
  const KickCalibration result = calibrate_white_noise_kick(config, report_run);
  if (log && !(interrupt != nullptr && *interrupt != 0)) {
    std::snprintf(line, sizeof line, "%s: kick dv = %.6g (steady T %.6g, tolerance %.0f %%)",
                  result.converged ? "calibrated" : "calibration did not converge, using closest",
                  result.kick, result.temperature, 100.0 * config.tolerance);
    log(line);
  }
  forcing.kick = result.kick;
  forcing.calibrated_temperature = forcing.target_temperature;
  forcing.target_temperature = 0.0;
  return forcing;
}

}  // namespace gran::sim
