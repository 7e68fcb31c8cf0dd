#include "gran/sim/accelerated_bath.hpp"

#include <cmath>
#include <stdexcept>

#include "gran/formats/parameter_keys.hpp"

namespace gran::sim {

AcceleratedBath::AcceleratedBath(double acceleration) : acceleration_(acceleration) {
  if (!(acceleration > 0.0) || !std::isfinite(acceleration)) {
    throw std::invalid_argument(
        "--acceleration: expected a positive, finite acceleration a [v0^2/sigma], found " +
        std::to_string(acceleration));
  }
}

formats::Parameters AcceleratedBath::parameters() const {
  return {{std::string(formats::parameter_keys::forcing_acceleration), acceleration_}};
}

void AcceleratedBath::redraw(ForcingContext& ctx, std::size_t i) const {
  const double phi = ctx.rng().angle();
  ctx.set_acceleration(i, acceleration_ * Eigen::Vector2d{std::cos(phi), std::sin(phi)});
}

void AcceleratedBath::start(ForcingContext& ctx) {
  for (std::size_t i = 0; i < ctx.particle_count(); ++i) redraw(ctx, i);
}

void AcceleratedBath::after_collision(ForcingContext& ctx, std::size_t i, std::size_t j) {
  redraw(ctx, i);
  redraw(ctx, j);
}

}  // namespace gran::sim
