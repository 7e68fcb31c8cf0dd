#pragma once
// gran-analyze snapshot: reads one frame of a trajectory and draws it (snapshot.hpp).

#include <filesystem>
#include <iosfwd>
#include <string>

#include "gran/analysis/snapshot.hpp"

namespace gran::analysis {

struct SnapshotConfig {
  std::filesystem::path input;
  std::string frame = "-1";       ///< --frame K: index, negative counts from the end (-1: last)
  std::string color = "sign-vx";  ///< --color sign-vx|vx|vy|speed
  int width = 800;                ///< --width: box width in pixels (points for SVG/PDF)
  std::filesystem::path output;   ///< -o: .png, .svg or .pdf
};

/// Throws formats::FormatError for a bad file, std::invalid_argument for a bad option.
SnapshotImage run_snapshot(const SnapshotConfig& config, std::ostream& summary);

}  // namespace gran::analysis
