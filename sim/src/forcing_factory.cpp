#include "gran/sim/forcing_factory.hpp"

#include <stdexcept>

namespace gran::sim {

std::unique_ptr<Forcing> make_forcing(const ForcingConfig& config) {
  if (config.model == "none") return std::make_unique<NoForcing>();
  if (config.model == "white-noise" || config.model == "accelerated" ||
      config.model == "boltzmann") {
    throw std::invalid_argument("--forcing " + config.model +
                                ": this heat bath is not implemented in this build (issue 4); "
                                "available: none");
  }
  throw std::invalid_argument(
      "--forcing: expected none, white-noise, accelerated or boltzmann, "
      "found '" +
      config.model + "'");
}

}  // namespace gran::sim
