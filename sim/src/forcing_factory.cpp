#include "gran/sim/forcing_factory.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

#include "gran/sim/accelerated_bath.hpp"
#include "gran/sim/boltzmann_bath.hpp"
#include "gran/sim/white_noise_bath.hpp"

namespace gran::sim {

namespace {

void refuse_unless(bool used, double value, const char* option, const std::string& model) {
  if (!used && value != 0.0) {
    throw std::invalid_argument(std::string(option) + ": not used by --forcing " + model);
  }
}

}  // namespace

void validate_forcing(const ForcingConfig& config) {
  const std::string& m = config.model;
  if (m != "none" && m != "white-noise" && m != "accelerated" && m != "boltzmann") {
    throw std::invalid_argument(
        "--forcing: expected none, white-noise, accelerated or boltzmann, found '" + m + "'");
  }
  const bool white = m == "white-noise";
  refuse_unless(white, config.kick, "--kick", m);
  refuse_unless(white, config.target_temperature, "--target-temperature", m);
  refuse_unless(white, config.remove_drift ? 1.0 : 0.0, "--remove-drift", m);
  refuse_unless(m == "accelerated", config.acceleration, "--acceleration", m);
  refuse_unless(m == "accelerated", config.redraw_probability == 1.0 ? 0.0 : 1.0,
                "--redraw-probability", m);
  refuse_unless(m == "boltzmann", config.bath_temperature, "--bath-temperature", m);
  refuse_unless(m == "boltzmann", config.bath_particles == 1 ? 0.0 : 1.0, "--bath-particles", m);
  if (white) {
    if (config.kick != 0.0 && config.target_temperature != 0.0) {
      throw std::invalid_argument(
          "--target-temperature: give either --kick DV or --target-temperature T, not both");
    }
    if (config.kick == 0.0 && config.target_temperature == 0.0) {
      throw std::invalid_argument(
          "--forcing white-noise: needs --kick DV or --target-temperature T");
    }
    if (config.target_temperature != 0.0 &&
        !(config.target_temperature > 0.0 && std::isfinite(config.target_temperature))) {
      throw std::invalid_argument(
          "--target-temperature: expected a positive, finite temperature [m v0^2], found " +
          std::to_string(config.target_temperature));
    }
  }
  // The baths' constructors check their own values (naming the option).
  if (white && config.kick != 0.0) (void)make_forcing(config);
  if (m == "accelerated" || m == "boltzmann") (void)make_forcing(config);
}

std::unique_ptr<Forcing> make_forcing(const ForcingConfig& config) {
  if (config.model == "none") return std::make_unique<NoForcing>();
  if (config.model == "white-noise") {
    if (config.kick == 0.0) {
      throw std::invalid_argument(
          "--forcing white-noise: needs --kick DV or --target-temperature T (calibrated first)");
    }
    return std::make_unique<WhiteNoiseBath>(config.kick, config.remove_drift,
                                            config.calibrated_temperature);
  }
  if (config.model == "accelerated") {
    return std::make_unique<AcceleratedBath>(config.acceleration, config.redraw_probability);
  }
  if (config.model == "boltzmann") {
    return std::make_unique<BoltzmannBath>(config.bath_particles, config.bath_temperature);
  }
  throw std::invalid_argument(
      "--forcing: expected none, white-noise, accelerated or boltzmann, "
      "found '" +
      config.model + "'");
}

}  // namespace gran::sim
