#pragma once
// `--forcing accelerated` (air-table pucks): every particle moves with a constant acceleration
// of fixed magnitude a in its own uniformly random direction; each partner of a collision gets
// a fresh direction right after it with probability P (--redraw-probability, default 1: both
// always), and keeps its direction otherwise (docs/physics.md, the heat baths). Flights are
// parabolas, which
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
  /// acceleration: a > 0 [v0^2/sigma]; redraw_probability: P in (0, 1]. Throws
  /// std::invalid_argument naming --acceleration or --redraw-probability.
  explicit AcceleratedBath(double acceleration, double redraw_probability = 1.0);

  [[nodiscard]] std::string name() const override { return "accelerated"; }
  [[nodiscard]] bool uses_acceleration() const override { return true; }
  [[nodiscard]] formats::Parameters parameters() const override;
  /// Gives every particle its first random direction.
  void start(ForcingContext& ctx) override;
  /// Redraws the directions of i and j: both at P = 1 (two angle draws, nothing else); else
  /// for i, then j, one uniform u and, if u < P, a new direction.
  void after_collision(ForcingContext& ctx, std::size_t i, std::size_t j) override;

  [[nodiscard]] double acceleration() const { return acceleration_; }
  [[nodiscard]] double redraw_probability() const { return redraw_probability_; }

 private:
  void redraw(ForcingContext& ctx, std::size_t i) const;
  void maybe_redraw(ForcingContext& ctx, std::size_t i) const;
  double acceleration_;        ///< a [v0^2/sigma]
  double redraw_probability_;  ///< P
};

}  // namespace gran::sim
