#pragma once
// Choosing the white-noise kick dv for a requested steady temperature (--target-temperature).
//
// 1. Mean field (docs/physics.md, "Choosing the kick"): two kicks per collision put in m dv^2 per
//    collision on average, a collision dissipates m (1 - e^2)_eff <u^2>_coll / 4 with
//    <u^2>_coll = 4T, so dv = sqrt((1 - e^2)_eff T). (1 - e^2)_eff is averaged over the
//    Maxwellian distribution of approach speeds at collisions, P(u) = (u / 2T) exp(-u^2 / 4T),
//    weighted by u^2.
// 2. Velocity correlations make the real dissipation smaller, so the steady temperature comes
//    out higher than the mean field says. Short calibration runs measure the steady T(dv) and
//    correct dv on the mean-field scaling T = c dv^2, with c averaged (geometrically) over the
//    last three runs so that one noisy run cannot throw dv far off, until
//    |T - target| <= tolerance * target.

#include <functional>
#include <vector>

namespace gran::sim {

/// (1 - e^2)_eff = <(1 - e(u)^2) u^2>_coll / <u^2>_coll at temperature T > 0 [m v0^2], for
/// the restitution e(u) (u in v0). Composite Simpson quadrature over u in [0, 14 sqrt(T)];
/// relative accuracy about 1e-7 for the paper's e(u).
double effective_inelasticity(double temperature, const std::function<double(double)>& restitution);

/// The mean-field kick dv [v0] for steady temperature T [m v0^2]. Throws std::invalid_argument
/// naming --target-temperature if T is not positive, or if e(u) = 1 (nothing to balance).
double mean_field_kick(double temperature, const std::function<double(double)>& restitution);

/// One calibration run: the kick used and the steady temperature it gave.
struct CalibrationRun {
  double kick;         ///< dv [v0]
  double temperature;  ///< steady T [m v0^2], V_cm subtracted
  double error;        ///< its standard error [m v0^2]
};

struct KickCalibration {
  double kick = 0.0;         ///< the chosen dv [v0]: that of the run closest to the target
  double temperature = 0.0;  ///< the steady T that run gave [m v0^2]
  bool converged = false;    ///< |T - target| <= tolerance * target reached
  std::vector<CalibrationRun> runs;
};

/// Refines `initial_kick` by calling `measure(dv)` (a short run returning its steady
/// temperature) at most `max_runs` times. target > 0, 0 < tolerance < 1, initial_kick > 0,
/// max_runs >= 1; throws std::invalid_argument otherwise.
KickCalibration calibrate_kick(double target_temperature, double tolerance, double initial_kick,
                               const std::function<CalibrationRun(double)>& measure, int max_runs);

}  // namespace gran::sim
