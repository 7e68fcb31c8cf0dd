#pragma once
// The frame interval of a trajectory for an analysis that lags frames by whole intervals
// (gran-analyze vortex --lag, currents --max-lag).

#include <string>

#include "gran/formats/trajectory_reader.hpp"

namespace gran::analysis {

/// The mean spacing of the frame times of `reader`, sigma/v0 (NaN for one frame). Throws
/// formats::FormatError on <particles>/position/time, naming `option` as what needs them, if
/// the times are unknown or not equally spaced to 1e-6 relative.
double equal_frame_interval(const formats::TrajectoryReader& reader, const std::string& option);

}  // namespace gran::analysis
