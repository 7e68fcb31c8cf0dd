#pragma once
// Deterministic test trajectories: frames with random (fixed-seed) positions and velocities.

#include <cstdint>
#include <random>
#include <vector>

#include "gran/formats/trajectory_writer.hpp"

namespace gran::formats::testing {

/// A frame of n disks in an L x L box (wrapped positions, random images), seeded by `seed`.
inline Frame sample_frame(std::size_t n, double box, std::int64_t step, double time,
                          std::uint32_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> where(0.0, box);
  std::normal_distribution<double> speed(0.0, 1.0);
  std::uniform_int_distribution<int> image(-3, 3);
  Frame f;
  f.step = step;
  f.time = time;
  f.box = {box, box};
  for (std::size_t i = 0; i < n; ++i) {
    f.position.emplace_back(where(rng), where(rng));
    f.velocity.emplace_back(speed(rng), speed(rng));
    f.image.emplace_back(image(rng), image(rng));
  }
  return f;
}

/// A header with two observables, a collision log and a 3-word checkpoint.
inline TrajectoryHeader sample_header(std::size_t n) {
  TrajectoryHeader h;
  h.particle_count = n;
  h.observables = {{"kinetic_energy", "m v0^2", "total kinetic energy"},
                   {"interval_collisions", "1", "collisions in the interval"}};
  h.parameters = {{"particles", static_cast<std::int64_t>(n)},
                  {"box", 25.0},
                  {"restitution/model", std::string("paper")},
                  {"restitution/epsilon", 0.8},
                  {"command_line", std::string("gran-sim --particles 7")}};
  h.creator_version = "test 1.2.3";
  h.collision_log = true;
  h.checkpoint_words = 3;
  return h;
}

/// Frame k as the crash tests write it (tests/formats/crash_writer.cpp and
/// test_crash_safety.cpp, which checks every frame against these values): 5 logged collisions,
/// sample_frame(n, 25.0, k, t = k / 2 + 1/8, seed k + 1), observables {k, 5 k}, checkpoint
/// {k, k^2, k + 7}.
inline void write_crash_frame(TrajectoryWriter& writer, std::size_t n, std::size_t k) {
  const double t = 0.5 * static_cast<double>(k) + 0.125;
  const std::vector<CollisionRecord> records(5, {t - 0.01, 0, 1, 0.5, 0.75, 0.9, 0.475});
  writer.append_collisions(records);
  const double observables[2] = {static_cast<double>(k), static_cast<double>(5 * k)};
  const std::uint64_t state[3] = {k, k * k, k + 7};
  writer.write_frame(
      sample_frame(n, 25.0, static_cast<std::int64_t>(k), t, static_cast<std::uint32_t>(k + 1)),
      observables, state);
}

}  // namespace gran::formats::testing
