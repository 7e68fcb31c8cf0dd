#pragma once
// From the --forcing options to a Forcing object. Issue 4 adds its baths' fields here and the
// matching cases in src/forcing_factory.cpp; gran-sim registers the options.

#include <memory>
#include <string>

#include "gran/sim/forcing.hpp"

namespace gran::sim {

struct ForcingConfig {
  std::string model = "none";  ///< none | white-noise | accelerated | boltzmann
};

/// The bath for `config`. Throws std::invalid_argument naming --forcing for a model this build
/// does not provide (the message lists the ones it does).
std::unique_ptr<Forcing> make_forcing(const ForcingConfig& config);

}  // namespace gran::sim
