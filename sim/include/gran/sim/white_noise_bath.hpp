#pragma once
// `--forcing white-noise`: after every collision (i, j), two other particles k1 != k2, chosen
// uniformly among the N - 2 that did not collide, each get v += dv r_hat with a fixed kick
// speed dv and a uniformly random direction r_hat (docs/physics.md, the heat baths).
// k1 and k2 are drawn uniformly from all N and drawn again while they hit i, j or each other
// (probability about 5/N per collision).
//
// The kicks change the total momentum, so the centre of mass performs a random walk; the
// analyses subtract each frame's mean velocity. With remove_drift (--remove-drift, off by
// default) the two kicks of a collision are equal and opposite (k1 gets +dv r_hat, k2 gets
// -dv r_hat): total momentum is then conserved exactly and there is no drift to remove, while
// each particle still sees kicks of speed dv in a uniformly random direction; only the two
// kicks of one collision are correlated.
//
// The energy booked is the exact change of kinetic energy, m (|v + dv r_hat|^2 - |v|^2) / 2
// per kick (mean m dv^2 / 2, as the cross term averages to zero). Needs N >= 4.

#include <Eigen/Core>
#include <array>
#include <cstddef>
#include <string>
#include <vector>

#include "gran/sim/forcing.hpp"

namespace gran::sim {

class WhiteNoiseBath final : public Forcing {
 public:
  /// kick: dv > 0 [v0]. Throws std::invalid_argument naming --kick otherwise.
  /// target_temperature [m v0^2]: the --target-temperature dv was calibrated for, recorded in
  /// the parameters; 0 if dv was given directly.
  explicit WhiteNoiseBath(double kick, bool remove_drift = false, double target_temperature = 0.0);

  [[nodiscard]] std::string name() const override { return "white-noise"; }
  [[nodiscard]] formats::Parameters parameters() const override;
  /// Checks the particle count (N >= 4: two colliders and two distinct others).
  void start(ForcingContext& ctx) override;
  void after_collision(ForcingContext& ctx, std::size_t i, std::size_t j) override;
  /// The two particles of draw(), with no collider to avoid.
  [[nodiscard]] bool next_touched(Rng& rng, std::size_t n,
                                  std::vector<std::size_t>& touched) const override;

  [[nodiscard]] double kick() const { return kick_; }
  [[nodiscard]] bool remove_drift() const { return remove_drift_; }

 private:
  /// One collision's draws: the two particles and their velocity changes.
  struct Kicks {
    std::array<std::size_t, 2> particles;
    Eigen::Vector2d first, second;
  };
  /// Draws the kicks of a collision of i and j (no particle is avoided if i, j >= n): the
  /// draws of after_collision and next_touched.
  Kicks draw(Rng& rng, std::size_t n, std::size_t i, std::size_t j) const;

  double kick_;  ///< dv [v0]
  bool remove_drift_;
  double target_temperature_;  ///< [m v0^2], 0 = none
};

}  // namespace gran::sim
