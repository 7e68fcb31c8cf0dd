#include "gran/sim/boltzmann_bath.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "gran/formats/parameter_keys.hpp"

namespace gran::sim {

BoltzmannBath::BoltzmannBath(std::int64_t bath_particles, double bath_temperature)
    : bath_particles_(0), bath_temperature_(bath_temperature) {
  if (bath_particles < 1) {
    throw std::invalid_argument("--bath-particles: expected at least 1 particle, found " +
                                std::to_string(bath_particles));
  }
  if (!(bath_temperature > 0.0) || !std::isfinite(bath_temperature)) {
    throw std::invalid_argument(
        "--bath-temperature: expected a positive, finite temperature T_b [m v0^2], found " +
        std::to_string(bath_temperature));
  }
  bath_particles_ = static_cast<std::size_t>(bath_particles);
  chosen_.reserve(bath_particles_);
  picked_.reserve(bath_particles_);
  velocities_.reserve(bath_particles_);
}

formats::Parameters BoltzmannBath::parameters() const {
  namespace keys = formats::parameter_keys;
  return {{std::string(keys::forcing_bath_particles), static_cast<std::int64_t>(bath_particles_)},
          {std::string(keys::forcing_bath_temperature), bath_temperature_}};
}

void BoltzmannBath::start(ForcingContext& ctx) {
  if (bath_particles_ > ctx.particle_count()) {
    throw std::invalid_argument(
        "--bath-particles: expected at most N = " + std::to_string(ctx.particle_count()) +
        " particles, found " + std::to_string(bath_particles_));
  }
}

void BoltzmannBath::draw(Rng& rng, std::size_t n, std::vector<std::size_t>& particles,
                         std::vector<Eigen::Vector2d>* velocities) const {
  const double speed_scale = std::sqrt(bath_temperature_);  // m = 1
  chosen_.clear();
  for (std::size_t picked = 0; picked < bath_particles_; ++picked) {
    // Uniform among the n - picked particles not chosen yet: skip the chosen ones in order.
    std::size_t k = rng.below(n - picked);
    for (std::size_t c : chosen_) {
      if (k >= c) ++k;
    }
    chosen_.insert(std::upper_bound(chosen_.begin(), chosen_.end(), k), k);
    particles.push_back(k);
    const double vx = speed_scale * rng.normal();
    const double vy = speed_scale * rng.normal();
    if (velocities != nullptr) velocities->emplace_back(vx, vy);
  }
}

void BoltzmannBath::after_collision(ForcingContext& ctx, std::size_t /*i*/, std::size_t /*j*/) {
  picked_.clear();
  velocities_.clear();
  draw(ctx.rng(), ctx.particle_count(), picked_, &velocities_);
  for (std::size_t p = 0; p < picked_.size(); ++p) {
    const Eigen::Vector2d before = ctx.velocity(picked_[p]);
    ctx.set_velocity(picked_[p], velocities_[p]);
    ctx.add_injected_energy(0.5 * (velocities_[p].squaredNorm() - before.squaredNorm()));
  }
}

bool BoltzmannBath::next_touched(Rng& rng, std::size_t n, std::vector<std::size_t>& touched) const {
  touched.clear();
  draw(rng, n, touched, nullptr);
  return true;
}

}  // namespace gran::sim
