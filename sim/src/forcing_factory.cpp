#include "gran/sim/forcing_factory.hpp"

#include <stdexcept>

#include "gran/sim/accelerated_bath.hpp"
#include "gran/sim/boltzmann_bath.hpp"
#include "gran/sim/white_noise_bath.hpp"

namespace gran::sim {

std::unique_ptr<Forcing> make_forcing(const ForcingConfig& config) {
  if (config.model == "none") return std::make_unique<NoForcing>();
  if (config.model == "white-noise") {
    if (config.kick == 0.0) {
      throw std::invalid_argument(
          "--forcing white-noise: needs --kick DV or --target-temperature T");
    }
    return std::make_unique<WhiteNoiseBath>(config.kick, config.remove_drift,
                                            config.target_temperature);
  }
  if (config.model == "accelerated") {
    return std::make_unique<AcceleratedBath>(config.acceleration);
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
