#pragma once
// The pair loop of the co-moving flow field (flow_field.hpp): bins every neighbour of every
// centre. Private to gran_analysis; FlowField validates the frames and the grid first.

#include <cstddef>

#include "gran/analysis/flow_field.hpp"
#include "gran/analysis/frame_view.hpp"

namespace gran::analysis::detail {

/// The binned sums of one origin/later frame pair (every FlowFieldSums member but density).
/// The work is split into pieces that depend on the frames and the grid only, each summed from
/// zero and added in piece order, so the result has the same bits for any `threads` >= 1.
/// `subtract_mean_velocity`: velocities relative to each frame's mean velocity. `displacement`:
/// subtracted from every separation x_j(t') - x_i(t) (the centre of mass's, LaggedFrames).
FlowFieldSums flow_field_sums(const FrameView& origin, const FrameView& later, const FlowGrid& grid,
                              bool subtract_mean_velocity, std::size_t threads,
                              const Eigen::Vector2d& displacement = Eigen::Vector2d::Zero());

}  // namespace gran::analysis::detail
