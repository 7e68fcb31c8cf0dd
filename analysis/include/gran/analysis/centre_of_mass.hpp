#pragma once
// Where the centre of mass is. Forcings that do not conserve momentum (white noise without
// --remove-drift, the accelerated bath) make the whole gas drift. Analyses that subtract the
// frame's mean velocity work in the centre-of-mass frame; those comparing two frames (time
// correlations, time-lagged fields) must then also follow the centre of mass's displacement,
// or the drift shifts every later position and turns every Fourier phase.

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <span>
#include <stdexcept>
#include <string>

#include "gran/formats/frame.hpp"

namespace gran::analysis {

/// The mean of the unwrapped positions position + image * L, sigma. Without image counters
/// (an empty `image`) the positions are taken as unwrapped.
inline Eigen::Vector2d centre_of_mass(const Eigen::Vector2d& box,
                                      std::span<const Eigen::Vector2d> position,
                                      std::span<const Eigen::Vector2i> image) {
  if (!image.empty() && image.size() != position.size()) {
    throw std::invalid_argument("centre of mass: " + std::to_string(image.size()) +
                                " image counters for " + std::to_string(position.size()) +
                                " positions");
  }
  Eigen::Vector2d sum = Eigen::Vector2d::Zero();
  Eigen::Vector2d shifts = Eigen::Vector2d::Zero();
  for (std::size_t i = 0; i < position.size(); ++i) {
    sum += position[i];
    if (!image.empty()) shifts += image[i].cast<double>();
  }
  const double n = position.empty() ? 1.0 : static_cast<double>(position.size());
  return (sum + shifts.cwiseProduct(box)) / n;
}

/// Whether a gas's mean velocity vanishes, below 1e-6 of its rms speed: a gas at rest, as a
/// momentum-conserving run from zero total momentum, whose mean stored in float32 is at the
/// rounding, about 1e-7. Such a drift moves the gas by less than 1e-6 of the way a particle
/// travels, so the gas does not drift.
inline bool at_rest(std::span<const Eigen::Vector2d> velocity) {
  Eigen::Vector2d mean = Eigen::Vector2d::Zero();
  double square_sum = 0.0;
  for (const Eigen::Vector2d& v : velocity) {
    mean += v;
    square_sum += v.squaredNorm();
  }
  const double n = static_cast<double>(std::max<std::size_t>(velocity.size(), 1));
  return (mean / n).norm() <= 1e-6 * std::sqrt(square_sum / n);
}

/// The centre of mass of a frame read from a file, whose positions are wrapped: from its image
/// counters; for a frame without them of a gas at_rest the origin, as such a gas does not
/// drift and any fixed point will do. Any other frame without image counters is refused,
/// naming `who` (the analysis) and saying what to do `instead`.
inline Eigen::Vector2d file_centre_of_mass(const formats::Frame& frame, const std::string& who,
                                           const std::string& instead) {
  if (!frame.image.empty() || frame.position.empty()) {
    return centre_of_mass(frame.box, frame.position, frame.image);
  }
  if (at_rest(frame.velocity)) return Eigen::Vector2d::Zero();
  throw std::invalid_argument(
      who +
      ": the file has no periodic image counters (the `image` element of its particles group) "
      "and the frame's mean velocity is not zero: the gas drifts, and velocities relative to "
      "the frame's mean need positions that move with it, which only image counters (or "
      "unwrapped positions) give; write the file with them, or " +
      instead);
}

}  // namespace gran::analysis
