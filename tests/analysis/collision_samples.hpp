#pragma once
// Synthetic collision logs for the collisions tests.

#include <cmath>
#include <random>
#include <vector>

#include "gran/formats/frame.hpp"

namespace gran::analysis::test {

// Collisions of a Maxwellian gas at temperature T under molecular chaos: relative velocity
// g = v1 - v2 Gaussian with variance 2T per component, kept with probability proportional to
// |g| (the collision rate), impact parameter b uniform in [-1, 1], so u = |g| sqrt(1 - b^2).
inline std::vector<formats::CollisionRecord> elastic_log(std::size_t n, double t, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> g(0.0, std::sqrt(2.0 * t));
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  const double g_max = 14.0 * std::sqrt(t);
  std::vector<formats::CollisionRecord> log;
  while (log.size() < n) {
    const double speed = std::hypot(g(rng), g(rng));
    if (uniform(rng) * g_max > speed) continue;
    const double b = 2.0 * uniform(rng) - 1.0;
    formats::CollisionRecord r;
    r.time = static_cast<double>(log.size());
    r.relative_speed = speed;
    r.approach_speed = speed * std::sqrt(1.0 - b * b);
    log.push_back(r);
  }
  return log;
}

}  // namespace gran::analysis::test
