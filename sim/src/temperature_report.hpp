#pragma once
// After a run: has the recorded temperature stopped drifting? (steady_state.hpp)

#include <filesystem>
#include <string>

namespace gran::sim {

/// One line for the user from the interval temperatures of the frames in `trajectory` (the
/// time average of (1/2N) sum m |v - V_cm|^2 over each interval, frames 1 on): from which frame
/// the temperature is steady, its mean and error, and what to discard; or that it is still
/// drifting. Empty if the file has fewer than 21 frames (too short to tell).
std::string temperature_report(const std::filesystem::path& trajectory);

}  // namespace gran::sim
