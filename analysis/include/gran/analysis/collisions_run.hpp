#pragma once
// gran-analyze collisions: reads the collision log (/events/collisions) of each trajectory
// file, takes T over the same time window from the observables, runs CollisionDistribution in
// time blocks and writes one result table per input file (data-schema/results/collisions.md).

#include <cstddef>
#include <filesystem>
#include <iosfwd>
#include <string>
#include <vector>

#include "gran/analysis/pass_options.hpp"
#include "gran/formats/progress.hpp"
#include "gran/formats/result_writer.hpp"

namespace gran::analysis {

struct CollisionsConfig {
  std::vector<std::filesystem::path> inputs;  ///< trajectory files with a collision log
  std::filesystem::path output;               ///< .h5 or .csv
  double bin_width = 0.1;                     ///< histogram bin width in v / sqrt(T), dimensionless
  double x_max = 8.0;                         ///< upper edge of the last bin in v / sqrt(T)
  std::size_t blocks = 10;  ///< time blocks of consecutive collisions for the error bars
  bool ensemble = false;    ///< one table per state (trajectory_pass.hpp, PassConfig::ensemble)
  formats::ProgressOptions progress;  ///< --progress / --quiet (gran/formats/progress.hpp)
  PassOptions pass;                   ///< --threads, --partial, merge (pass_options.hpp)
  std::string command_line;
};

/// The frame intervals (t[k-1], t[k]] that overlap [t_first, t_last]: [first, last] inclusive,
/// 1 <= first <= last < times.size(). Throws std::invalid_argument for fewer than two frames.
struct FrameWindow {
  std::size_t first = 1;
  std::size_t last = 1;
};
FrameWindow frame_window(const std::vector<double>& times, double t_first, double t_last);

class TrajectoryInput;

/// The result table of one input (named input.table_name("collisions")), as run_collisions
/// writes it; prints its summary line to `summary`. Throws as run_collisions.
formats::ResultTable analyze_collisions_file(const CollisionsConfig& config,
                                             const TrajectoryInput& input, std::ostream& summary);

/// The result set run_collisions writes (nothing written); summary lines on `summary`.
[[nodiscard]] formats::ResultSet collisions_results(const CollisionsConfig& config,
                                                    std::ostream& summary);

/// Runs the analysis and writes config.output; prints a short summary to `summary`.
/// Throws formats::FormatError for bad files (no collision log: says how to record one),
/// std::invalid_argument for bad options.
void run_collisions(const CollisionsConfig& config, std::ostream& summary);

}  // namespace gran::analysis
