#pragma once
// `--forcing boltzmann`: after every collision, K distinct particles (--bath-particles K,
// default 1) chosen uniformly among all N get a completely new velocity drawn from the 2D
// Maxwell-Boltzmann distribution at the bath temperature T_b (--bath-temperature TB): each
// component Gaussian with variance T_b / m (docs/physics.md, the heat baths). The energy booked is
// the exact change of kinetic energy of each redrawn particle.

#include <Eigen/Core>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "gran/sim/forcing.hpp"

namespace gran::sim {

class BoltzmannBath final : public Forcing {
 public:
  /// bath_particles: K >= 1; bath_temperature: T_b > 0 [m v0^2]. Throws std::invalid_argument
  /// naming --bath-particles / --bath-temperature otherwise.
  BoltzmannBath(std::int64_t bath_particles, double bath_temperature);

  [[nodiscard]] std::string name() const override { return "boltzmann"; }
  [[nodiscard]] formats::Parameters parameters() const override;
  /// Checks K <= N.
  void start(ForcingContext& ctx) override;
  void after_collision(ForcingContext& ctx, std::size_t i, std::size_t j) override;
  /// The K particles of draw().
  [[nodiscard]] bool next_touched(Rng& rng, std::size_t n,
                                  std::vector<std::size_t>& touched) const override;

  [[nodiscard]] std::size_t bath_particles() const { return bath_particles_; }
  [[nodiscard]] double bath_temperature() const { return bath_temperature_; }

 private:
  /// One collision's draws, those of after_collision and next_touched: the K particles in
  /// the order picked, appended to `particles`, and their new velocities (left out if
  /// `velocities` is null; the draws are the same).
  void draw(Rng& rng, std::size_t n, std::vector<std::size_t>& particles,
            std::vector<Eigen::Vector2d>* velocities) const;

  std::size_t bath_particles_;               ///< K
  double bath_temperature_;                  ///< T_b [m v0^2]
  mutable std::vector<std::size_t> chosen_;  ///< scratch of draw: the picks so far, ascending
  std::vector<std::size_t> picked_;          ///< scratch: this collision's picks, in order
  std::vector<Eigen::Vector2d> velocities_;  ///< scratch: their new velocities
};

}  // namespace gran::sim
