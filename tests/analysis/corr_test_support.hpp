#pragma once
// Synthetic frames and an independent brute-force reference for the corr tests.

#include <cmath>
#include <random>
#include <vector>

#include "gran/analysis/velocity_correlation.hpp"

namespace gran::analysis::test {

/// Uniformly random positions in an L x L box, zero velocities.
inline formats::Frame random_positions(std::size_t n, double box, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(0.0, box);
  formats::Frame frame;
  frame.box = {box, box};
  for (std::size_t i = 0; i < n; ++i) frame.position.emplace_back(u(rng), u(rng));
  frame.velocity.assign(n, Eigen::Vector2d::Zero());
  return frame;
}

/// All pairs, O(N^2), minimum image by rounding: written independently of the library's cell
/// lists to check them.
inline CorrelationSums brute_force(const formats::Frame& frame, double dr, double r_max) {
  const auto bins = static_cast<std::size_t>(std::ceil(r_max / dr - 1e-9));
  CorrelationSums sums(bins);
  const std::size_t n = frame.size();
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t j = i + 1; j < n; ++j) {
      Eigen::Vector2d d = frame.position[j] - frame.position[i];
      d.x() -= frame.box.x() * std::round(d.x() / frame.box.x());
      d.y() -= frame.box.y() * std::round(d.y() / frame.box.y());
      const double r = d.norm();
      if (r >= r_max) continue;
      const Eigen::Vector2d k = d / r;
      const Eigen::Vector2d p{-k.y(), k.x()};
      const auto b = static_cast<std::size_t>(r / dr);
      sums.pairs[b] += 1.0;
      sums.par[b] += frame.velocity[i].dot(k) * frame.velocity[j].dot(k);
      sums.perp[b] += frame.velocity[i].dot(p) * frame.velocity[j].dot(p);
    }
  }
  return sums;
}

}  // namespace gran::analysis::test
