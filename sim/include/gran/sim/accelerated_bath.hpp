#pragma once
// `--forcing accelerated` (air-table pucks): every particle moves with a constant acceleration
// of fixed magnitude a in its own uniformly random direction; both partners of a collision get
// a fresh direction right after it (docs/physics.md, the heat baths). Flights are parabolas, which
// the engine's Accelerated motion policy handles (parabolic_contact.hpp).
//
// The bath makes no velocity jumps, so it books no energy itself: the energy it injects is
// the work of the accelerations during free flight, m a_i . (r_i(t2) - r_i(t1)) per flight,
// i.e. the flight's kinetic-energy change, which the engine books (forcing.hpp).

#include <cstddef>
#include <string>

#include "gran/sim/forcing.hpp"

namespace gran::sim {

class AcceleratedBath final : public Forcing {
 public:
  /// acceleration: a > 0 [v0^2/sigma]. Throws std::invalid_argument naming --acceleration.
  explicit AcceleratedBath(double acceleration);

  [[nodiscard]] std::string name() const override { return "accelerated"; }
  [[nodiscard]] bool uses_acceleration() const override { return true; }
  [[nodiscard]] formats::Parameters parameters() const override;
  /// Gives every particle its first random direction.
  void start(ForcingContext& ctx) override;
  /// Redraws the directions of i and j.
  void after_collision(ForcingContext& ctx, std::size_t i, std::size_t j) override;

  [[nodiscard]] double acceleration() const { return acceleration_; }

 private:
  void redraw(ForcingContext& ctx, std::size_t i) const;
  double acceleration_;  ///< a [v0^2/sigma]
};

}  // namespace gran::sim
