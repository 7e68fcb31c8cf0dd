#pragma once
// One synchronised snapshot of a two-dimensional system: what analyses consume and what the
// simulator writes. Plain data only; kernels take frames, never file handles.

#include <Eigen/Core>
#include <cstdint>
#include <vector>

namespace gran::formats {

struct Frame {
  std::int64_t step = 0;                  ///< frame counter of the writer (dimensionless)
  double time = 0.0;                      ///< simulated time, sigma / v0
  Eigen::Vector2d box{0.0, 0.0};          ///< periodic box edge lengths Lx, Ly, sigma
  std::vector<Eigen::Vector2d> position;  ///< sigma, wrapped into [0, L) per axis
  std::vector<Eigen::Vector2d> velocity;  ///< v0 (lab frame); empty if the file has none
  std::vector<Eigen::Vector2i> image;     ///< periodic image counters; empty if the file has none

  [[nodiscard]] std::size_t size() const { return position.size(); }
};

/// One binary collision as logged in /events/collisions.
struct CollisionRecord {
  double time = 0.0;            ///< sigma / v0
  std::int32_t i = 0;           ///< first particle index
  std::int32_t j = 0;           ///< second particle index
  double approach_speed = 0.0;  ///< u = (v_i - v_j) . k_hat before the collision, v0; > 0
  double relative_speed = 0.0;  ///< v_c = |v_i - v_j| before the collision, v0
  double restitution = 1.0;     ///< e(u) applied, dimensionless, in [0, 1]
  double impulse = 0.0;         ///< |dp| = m (1 + e) u / 2, m v0
};

}  // namespace gran::formats
