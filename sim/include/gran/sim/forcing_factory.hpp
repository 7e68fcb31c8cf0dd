#pragma once
// From the --forcing options to a Forcing object. Each bath has its fields here and the
// matching cases in src/forcing_factory.cpp; gran-sim registers the options.

#include <cstdint>
#include <memory>
#include <string>

#include "gran/sim/forcing.hpp"

namespace gran::sim {

struct ForcingConfig {
  std::string model = "none";  ///< none | white-noise | accelerated | boltzmann
  /// white-noise: kick speed dv [v0]; 0 = not given (then --target-temperature chooses it).
  double kick = 0.0;
  /// white-noise: make the two kicks of a collision equal and opposite (no momentum drift).
  bool remove_drift = false;
  /// white-noise: requested steady temperature [m v0^2]; 0 = not given.
  double target_temperature = 0.0;
  /// white-noise: the target temperature the kick was calibrated for [m v0^2], set (with
  /// kick, and target_temperature cleared) by resolve_white_noise_kick; recorded only.
  double calibrated_temperature = 0.0;
  double acceleration = 0.0;        ///< accelerated: a [v0^2/sigma]
  double redraw_probability = 1.0;  ///< accelerated: P, each partner's redraw after a collision
  std::int64_t bath_particles = 1;  ///< boltzmann: K particles redrawn per collision
  double bath_temperature = 0.0;    ///< boltzmann: T_b [m v0^2]
};

/// Checks the forcing options before any work: the model is known, its own options are valid
/// (--kick or --target-temperature for white noise, not both; --acceleration and
/// --redraw-probability; --bath-particles
/// and --bath-temperature) and no option of another bath is set. Throws std::invalid_argument
/// naming the option.
void validate_forcing(const ForcingConfig& config);

/// The bath for `config`. Throws std::invalid_argument naming --forcing for a model this build
/// does not provide (the message lists the ones it does).
std::unique_ptr<Forcing> make_forcing(const ForcingConfig& config);

}  // namespace gran::sim
