#include "gran/sim/white_noise_bath.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "gran/formats/parameter_keys.hpp"

namespace gran::sim {
namespace {

/// Adds `delta` to the velocity of particle k and returns the exact change of kinetic energy.
double kick_particle(ForcingContext& ctx, std::size_t k, const Eigen::Vector2d& delta) {
  const Eigen::Vector2d before = ctx.velocity(k);
  const Eigen::Vector2d after = before + delta;
  ctx.set_velocity(k, after);
  return 0.5 * (after.squaredNorm() - before.squaredNorm());
}

}  // namespace

std::size_t nth_not_excluded(std::size_t k, std::initializer_list<std::size_t> excluded) {
  for (std::size_t e : excluded) {
    if (k >= e) ++k;
  }
  return k;
}

WhiteNoiseBath::WhiteNoiseBath(double kick, bool remove_drift, double target_temperature)
    : kick_(kick), remove_drift_(remove_drift), target_temperature_(target_temperature) {
  if (!(kick > 0.0) || !std::isfinite(kick)) {
    throw std::invalid_argument("--kick: expected a positive, finite kick speed dv [v0], found " +
                                std::to_string(kick));
  }
}

formats::Parameters WhiteNoiseBath::parameters() const {
  namespace keys = formats::parameter_keys;
  formats::Parameters parameters{
      {std::string(keys::forcing_kick), kick_},
      {std::string(keys::forcing_remove_drift), std::int64_t{remove_drift_ ? 1 : 0}}};
  if (target_temperature_ > 0.0) {
    parameters[std::string(keys::forcing_target_temperature)] = target_temperature_;
  }
  return parameters;
}

void WhiteNoiseBath::start(ForcingContext& ctx) {
  if (ctx.particle_count() < 4) {
    throw std::invalid_argument("--forcing white-noise: needs at least 4 particles, found " +
                                std::to_string(ctx.particle_count()));
  }
}

void WhiteNoiseBath::after_collision(ForcingContext& ctx, std::size_t i, std::size_t j) {
  const std::size_t n = ctx.particle_count();
  Rng& rng = ctx.rng();
  const std::size_t lo = std::min(i, j);
  const std::size_t hi = std::max(i, j);
  const std::size_t k1 = nth_not_excluded(rng.below(n - 2), {lo, hi});
  // k2 uniform among the N - 3 particles other than i, j and k1 (exclusions sorted).
  std::size_t e[3] = {lo, hi, k1};
  std::sort(e, e + 3);
  const std::size_t k2 = nth_not_excluded(rng.below(n - 3), {e[0], e[1], e[2]});

  const auto [c1, s1] = rng.direction();
  const Eigen::Vector2d kick1 = kick_ * Eigen::Vector2d{c1, s1};
  Eigen::Vector2d kick2 = -kick1;
  if (!remove_drift_) {
    const auto [c2, s2] = rng.direction();
    kick2 = kick_ * Eigen::Vector2d{c2, s2};
  }
  ctx.add_injected_energy(kick_particle(ctx, k1, kick1) + kick_particle(ctx, k2, kick2));
}

}  // namespace gran::sim
