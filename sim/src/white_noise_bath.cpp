#include "gran/sim/white_noise_bath.hpp"

#include <cmath>
#include <stdexcept>
#include <vector>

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

// Inlined into both callers, as after_collision's own code would be.
[[gnu::always_inline]] inline WhiteNoiseBath::Kicks WhiteNoiseBath::draw(Rng& rng, std::size_t n,
                                                                         std::size_t i,
                                                                         std::size_t j) const {
  Kicks kicks;
  std::size_t k1 = rng.below(n);
  while (k1 == i || k1 == j) k1 = rng.below(n);
  std::size_t k2 = rng.below(n);
  while (k2 == i || k2 == j || k2 == k1) k2 = rng.below(n);
  kicks.particles = {k1, k2};
  const auto [c1, s1] = rng.direction();
  kicks.first = kick_ * Eigen::Vector2d{c1, s1};
  kicks.second = -kicks.first;
  if (!remove_drift_) {
    const auto [c2, s2] = rng.direction();
    kicks.second = kick_ * Eigen::Vector2d{c2, s2};
  }
  return kicks;
}

void WhiteNoiseBath::after_collision(ForcingContext& ctx, std::size_t i, std::size_t j) {
  const Kicks kicks = draw(ctx.rng(), ctx.particle_count(), i, j);
  ctx.add_injected_energy(kick_particle(ctx, kicks.particles[0], kicks.first) +
                          kick_particle(ctx, kicks.particles[1], kicks.second));
}

bool WhiteNoiseBath::next_touched(Rng& rng, std::size_t n,
                                  std::vector<std::size_t>& touched) const {
  const Kicks kicks = draw(rng, n, n, n);  // n is no particle: no collider to avoid
  touched.assign(kicks.particles.begin(), kicks.particles.end());
  return true;
}

}  // namespace gran::sim
