#include "gran/sim/kick_calibration.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace gran::sim {

double effective_inelasticity(double temperature,
                              const std::function<double(double)>& restitution) {
  if (!(temperature > 0.0) || !std::isfinite(temperature)) {
    throw std::invalid_argument("--target-temperature: expected a positive temperature, found " +
                                std::to_string(temperature));
  }
  // Weight u^2 P(u) ~ u^3 exp(-u^2 / 4T); beyond u = 14 sqrt(T) it is below 1e-20 of its peak.
  constexpr int intervals = 40000;  // even, for Simpson
  const double upper = 14.0 * std::sqrt(temperature);
  const double h = upper / intervals;
  double numerator = 0.0;
  double denominator = 0.0;
  for (int k = 0; k <= intervals; ++k) {
    const double u = h * k;
    const double weight = u * u * u * std::exp(-u * u / (4.0 * temperature));
    const double simpson = (k == 0 || k == intervals) ? 1.0 : (k % 2 == 1 ? 4.0 : 2.0);
    const double e = restitution(u);
    numerator += simpson * weight * (1.0 - e * e);
    denominator += simpson * weight;
  }
  return numerator / denominator;
}

double mean_field_kick(double temperature, const std::function<double(double)>& restitution) {
  const double inelasticity = effective_inelasticity(temperature, restitution);
  if (!(inelasticity > 0.0)) {
    throw std::invalid_argument(
        "--target-temperature: needs inelastic collisions (with e = 1 the kicks heat the gas "
        "forever and there is no steady temperature)");
  }
  return std::sqrt(inelasticity * temperature);
}

KickCalibration calibrate_kick(double target_temperature, double tolerance, double initial_kick,
                               const std::function<CalibrationRun(double)>& measure, int max_runs) {
  if (!(target_temperature > 0.0)) {
    throw std::invalid_argument("--target-temperature: expected a positive temperature, found " +
                                std::to_string(target_temperature));
  }
  if (!(tolerance > 0.0 && tolerance < 1.0)) {
    throw std::invalid_argument("calibration tolerance: expected a value in (0, 1), found " +
                                std::to_string(tolerance));
  }
  if (!(initial_kick > 0.0) || max_runs < 1) {
    throw std::invalid_argument("calibration: expected a positive initial kick and >= 1 run");
  }
  KickCalibration result;
  double kick = initial_kick;
  constexpr std::size_t memory = 3;  // runs averaged into the next correction
  for (int run = 0; run < max_runs; ++run) {
    CalibrationRun measured = measure(kick);
    measured.kick = kick;
    result.runs.push_back(measured);
    const double deviation = std::abs(measured.temperature - target_temperature);
    if (run == 0 || deviation < std::abs(result.temperature - target_temperature)) {
      result.kick = kick;
      result.temperature = measured.temperature;
    }
    if (deviation <= tolerance * target_temperature) {
      result.converged = true;
      break;
    }
    if (!(measured.temperature > 0.0)) break;  // nothing to correct from
    // T = c dv^2: the geometric mean of c over the last few runs averages their noise.
    double log_c = 0.0;
    const std::size_t first = result.runs.size() > memory ? result.runs.size() - memory : 0;
    for (std::size_t k = first; k < result.runs.size(); ++k) {
      const CalibrationRun& r = result.runs[k];
      log_c += std::log(r.temperature / (r.kick * r.kick));
    }
    log_c /= static_cast<double>(result.runs.size() - first);
    kick = std::sqrt(target_temperature / std::exp(log_c));
  }
  return result;
}

}  // namespace gran::sim
