#pragma once
// A ForcingContext over plain velocity and acceleration arrays, so the baths can be tested
// without the engine: every change goes to the arrays, every booked energy is summed, and the
// particles a bath touched are recorded.

#include <Eigen/Core>
#include <cstddef>
#include <set>
#include <vector>

#include "gran/sim/forcing.hpp"

namespace gran::sim::testing {

class ArrayForcingContext final : public ForcingContext {
 public:
  ArrayForcingContext(std::size_t n, std::uint64_t seed)
      : velocities(n, Eigen::Vector2d::Zero()),
        accelerations(n, Eigen::Vector2d::Zero()),
        random(seed, RngStream::forcing) {}

  [[nodiscard]] std::size_t particle_count() const override { return velocities.size(); }
  [[nodiscard]] double now() const override { return 0.0; }
  [[nodiscard]] Eigen::Vector2d velocity(std::size_t i) override { return velocities.at(i); }
  void set_velocity(std::size_t i, const Eigen::Vector2d& v) override {
    velocities.at(i) = v;
    touched.insert(i);
  }
  [[nodiscard]] Eigen::Vector2d acceleration(std::size_t i) const override {
    return accelerations.at(i);
  }
  void set_acceleration(std::size_t i, const Eigen::Vector2d& a) override {
    accelerations.at(i) = a;
    touched.insert(i);
  }
  Rng& rng() override { return random; }
  void add_injected_energy(double energy) override { injected += energy; }

  [[nodiscard]] double kinetic_energy() const {
    double sum = 0.0;
    for (const auto& v : velocities) sum += 0.5 * v.squaredNorm();
    return sum;
  }
  [[nodiscard]] Eigen::Vector2d momentum() const {
    Eigen::Vector2d sum = Eigen::Vector2d::Zero();
    for (const auto& v : velocities) sum += v;
    return sum;
  }

  std::vector<Eigen::Vector2d> velocities;
  std::vector<Eigen::Vector2d> accelerations;
  Rng random;
  double injected = 0.0;
  std::set<std::size_t> touched;
};

}  // namespace gran::sim::testing
