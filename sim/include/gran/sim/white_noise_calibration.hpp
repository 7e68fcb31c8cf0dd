#pragma once
// The calibration runs behind --target-temperature: short white-noise simulations of the same
// system (N, L, restitution, drift removal) that measure the steady temperature T(dv), driven by
// calibrate_kick (kick_calibration.hpp) from the mean-field dv.
//
// Each run starts from a fresh lattice at the target temperature (so the transient is short),
// runs `equilibrate` collisions per particle unrecorded, then `frames` intervals of
// `measure / frames` collisions per particle; the interval temperatures (time averages of
// (1/2N) sum m |v - V_cm|^2, V_cm subtracted) go through SteadyStateDetector, whose mean and
// block error are the run's result. Run k draws its lattice and kicks from streams of the seed
// mixed with k, so calibration never touches the production run's random numbers.

#include <csignal>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <string>

#include "gran/sim/forcing_factory.hpp"
#include "gran/sim/kick_calibration.hpp"
#include "gran/sim/restitution.hpp"

namespace gran::sim {

struct WhiteNoiseCalibrationConfig {
  std::size_t particles = 0;  ///< N
  double box = 0.0;           ///< L [sigma]
  Restitution restitution;
  bool remove_drift = false;
  std::uint64_t seed = 0;
  double target_temperature = 0.0;  ///< [m v0^2]
  /// Stop when |T - target| <= tolerance * target. Default 3 %: about twice the run-to-run
  /// scatter of the steady T of a calibration run at N = 500 (measured: 1.5-2 %, about twice
  /// the block error a single run reports, as T relaxes slowly), and well below the paper's
  /// 28-32 spread across box sizes.
  double tolerance = 0.03;
  std::int64_t equilibrate = 100;  ///< collisions per particle before measuring, each run
  std::int64_t measure = 800;      ///< collisions per particle measured, each run
  int frames = 30;                 ///< intervals the measurement is cut into
  int max_runs = 6;
  /// Non-zero when a signal asked to stop: the current run ends at its next frame and the
  /// calibration stops (the caller's run then notices the signal too).
  const volatile std::sig_atomic_t* interrupt = nullptr;
};

/// Runs the calibration, calling `on_run` (if set) with each run's number (from 0) and result
/// as it completes. Throws std::invalid_argument for bad settings (naming the option) and
/// SimulationError if a run fails.
KickCalibration calibrate_white_noise_kick(
    const WhiteNoiseCalibrationConfig& config,
    const std::function<void(int, const CalibrationRun&)>& on_run = {});

/// For `--forcing white-noise --target-temperature T` without --kick: calibrates dv for this
/// system (N, L, restitution, drift removal, seed) with the default run sizes, reports each run
/// through `log` (if set), and returns `forcing` with kick set to the chosen dv and the target
/// moved to calibrated_temperature (both are recorded in /parameters). Any other configuration is
/// returned unchanged. If the calibration does not reach its tolerance, the closest run's dv is
/// used and `log` says so.
ForcingConfig resolve_white_noise_kick(ForcingConfig forcing, std::size_t particles, double box,
                                       const Restitution& restitution, std::uint64_t seed,
                                       const std::function<void(const std::string&)>& log = {},
                                       const volatile std::sig_atomic_t* interrupt = nullptr);

/// One calibration run with kick dv (run number `run` selects its random streams).
CalibrationRun white_noise_steady_temperature(const WhiteNoiseCalibrationConfig& config,
                                              double kick, int run);

}  // namespace gran::sim
