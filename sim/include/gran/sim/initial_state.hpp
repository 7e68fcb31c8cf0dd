#pragma once
// The initial state of a fresh run: disks on a triangular lattice filling the periodic box,
// Gaussian velocities with zero total momentum rescaled to exactly the requested temperature.

#include <Eigen/Core>
#include <vector>

#include "gran/sim/random.hpp"

namespace gran::sim {

struct InitialState {
  std::vector<Eigen::Vector2d> position;  ///< sigma, in [0, L)
  std::vector<Eigen::Vector2d> velocity;  ///< v0
};

/// `particles` disks of diameter 1 in a square box of side `box` (sigma) at temperature
/// `temperature` (m v0^2, per degree of freedom, V_cm = 0). Throws std::invalid_argument naming
/// --packing if no lattice of the box leaves neighbours at least 1 sigma apart.
InitialState make_lattice_state(std::size_t particles, double box, double temperature, Rng& rng);

}  // namespace gran::sim
