#pragma once
// What the per-frame kernels read of a frame: the box, positions and velocities, as views.
// A formats::Frame converts to it implicitly; callers holding the coordinates elsewhere (the
// Python module's numpy arrays) pass them without copying.

#include <Eigen/Core>
#include <cstddef>
#include <span>

#include "gran/formats/frame.hpp"

namespace gran::analysis {

struct FrameView {
  Eigen::Vector2d box{0.0, 0.0};              ///< periodic box edge lengths Lx, Ly, sigma
  std::span<const Eigen::Vector2d> position;  ///< sigma
  std::span<const Eigen::Vector2d> velocity;  ///< v0; empty if there are none

  FrameView(const Eigen::Vector2d& box_edges, std::span<const Eigen::Vector2d> positions,
            std::span<const Eigen::Vector2d> velocities)
      : box(box_edges), position(positions), velocity(velocities) {}
  /// Implicit, so that every kernel taking a view also takes a Frame.
  FrameView(const formats::Frame& frame)
      : box(frame.box), position(frame.position), velocity(frame.velocity) {}

  [[nodiscard]] std::size_t size() const { return position.size(); }
};

}  // namespace gran::analysis
