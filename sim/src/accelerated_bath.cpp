#include "gran/sim/accelerated_bath.hpp"

#include <cmath>
#include <stdexcept>

#include "gran/formats/parameter_keys.hpp"

namespace gran::sim {

AcceleratedBath::AcceleratedBath(double acceleration, double redraw_probability)
    : acceleration_(acceleration), redraw_probability_(redraw_probability) {
  if (!(acceleration > 0.0) || !std::isfinite(acceleration)) {
    throw std::invalid_argument(
        "--acceleration: expected a positive, finite acceleration a [v0^2/sigma], found " +
        std::to_string(acceleration));
  }
  if (!(redraw_probability > 0.0 && redraw_probability <= 1.0)) {  // NaN fails both
    throw std::invalid_argument(
        "--redraw-probability: expected a probability P with 0 < P <= 1, found " +
        std::to_string(redraw_probability));
  }
}

formats::Parameters AcceleratedBath::parameters() const {
  namespace keys = formats::parameter_keys;
  return {{std::string(keys::forcing_acceleration), acceleration_},
          {std::string(keys::forcing_redraw_probability), redraw_probability_}};
}

void AcceleratedBath::redraw(ForcingContext& ctx, std::size_t i) const {
  const double phi = ctx.rng().angle();
  ctx.set_acceleration(i, acceleration_ * Eigen::Vector2d{std::cos(phi), std::sin(phi)});
}

void AcceleratedBath::maybe_redraw(ForcingContext& ctx, std::size_t i) const {
  if (ctx.rng().uniform() < redraw_probability_) redraw(ctx, i);
}

void AcceleratedBath::start(ForcingContext& ctx) {
  for (std::size_t i = 0; i < ctx.particle_count(); ++i) redraw(ctx, i);
}

void AcceleratedBath::after_collision(ForcingContext& ctx, std::size_t i, std::size_t j) {
  if (redraw_probability_ == 1.0) {  // no uniform drawn: the stream of runs without the option
    redraw(ctx, i);
    redraw(ctx, j);
    return;
  }
  maybe_redraw(ctx, i);
  maybe_redraw(ctx, j);
}

}  // namespace gran::sim
