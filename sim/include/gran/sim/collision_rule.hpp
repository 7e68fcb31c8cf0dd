#pragma once
// The binary collision of two equal, frictionless disks (mass m = 1): the normal relative
// velocity is reversed and scaled by e(u). Momentum is conserved (up to rounding of the two
// opposite updates), the kinetic energy drops by (1 - e^2) u^2 / 4.

#include "gran/sim/restitution.hpp"

namespace gran::sim {

struct CollisionOutcome {
  double approach_speed = 0.0;  ///< u = (v1 - v2) . k > 0, v0
  double restitution = 1.0;     ///< e(u)
  double impulse = 0.0;         ///< |dp| = m (1 + e) u / 2, m v0
  double energy_loss = 0.0;     ///< m (1 - e^2) u^2 / 4, m v0^2
};

/// Applies the rule to velocities (v1, v2) with unit normal (kx, ky) pointing from 1 to 2.
/// Precondition: u > 0 (the pair approaches).
inline CollisionOutcome apply_collision(double& v1x, double& v1y, double& v2x, double& v2y,
                                        double kx, double ky, const Restitution& restitution) {
  CollisionOutcome out;
  const double u = (v1x - v2x) * kx + (v1y - v2y) * ky;
  const double e = restitution(u);
  const double dp = 0.5 * (1.0 + e) * u;
  v1x -= dp * kx;
  v1y -= dp * ky;
  v2x += dp * kx;
  v2y += dp * ky;
  out.approach_speed = u;
  out.restitution = e;
  out.impulse = dp;
  out.energy_loss = 0.25 * (1.0 - e * e) * u * u;
  return out;
}

}  // namespace gran::sim
