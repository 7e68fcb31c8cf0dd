#pragma once
// gran-analyze vortex: reads trajectories, feeds the co-moving flow field (flow_field.hpp) one
// FlowField per lag, derives vorticity, stream function and vortex centres
// (vortex_structure.hpp) and writes one set of tables per input file (layout in
// data-schema/results/vortex.md).

#include <filesystem>
#include <iosfwd>
#include <optional>
#include <string>
#include <vector>

#include "gran/analysis/pass_options.hpp"
#include "gran/formats/progress.hpp"
#include "gran/formats/result_writer.hpp"
#include "gran/formats/trajectory_reader.hpp"

namespace gran::analysis {

struct VortexConfig {
  std::vector<std::filesystem::path> inputs;  ///< trajectory files, one table set each
  double extent = 10.0;  ///< --extent R: grid half-width to the outermost bin centre, sigma
  double bin = 1.0;      ///< --bin B: bin side, sigma
  /// --lag: Alder-Wainwright lags, sigma/v0, >= 0, each rounded to a whole number of frame
  /// intervals. Empty: the equal-time field only (lag 0).
  std::vector<double> lags;
  /// --frames start:stop:step selecting the origin frames; unset: about 100 frames spread
  /// evenly over the file (every ceil(F / 100)-th frame from the first).
  std::optional<std::string> frames;
  bool lab_frame = false;             ///< --lab-frame: do not subtract each frame's mean velocity
  std::size_t error_blocks = 10;      ///< blocks of origin frames behind the error bars
  std::filesystem::path output;       ///< -o: .h5 or .csv
  bool ensemble = false;              ///< one set of tables per state (trajectory_pass.hpp)
  formats::ProgressOptions progress;  ///< --progress / --quiet (gran/formats/progress.hpp)
  PassOptions pass;                   ///< --threads, --partial, merge (pass_options.hpp)
  std::string command_line;           ///< stored as provenance
};

/// One --lag as gran-analyze vortex uses it in a file.
struct LagPlan {
  double requested = 0.0;  ///< sigma/v0, as given
  std::size_t frames = 0;  ///< whole frame intervals: llround(requested / frame interval)
  double time = 0.0;       ///< frames * interval, sigma/v0
};

/// The lag `tau` (sigma/v0) in `reader`'s frames, by --lag's rule: the frame interval is the
/// mean spacing of the frame times, which must be equal to 1e-6 relative, and `tau` is rounded
/// to a whole number of intervals. Throws std::invalid_argument for a negative or non-finite
/// lag or a positive lag in a file of one frame, formats::FormatError for a file whose frame
/// times are unknown or unequally spaced.
LagPlan plan_lag(const formats::TrajectoryReader& reader, double tau);

/// Computes every table without writing it. Throws formats::FormatError for bad files and
/// std::invalid_argument (naming the option) for bad options.
formats::ResultSet compute_vortex(const VortexConfig& config, std::ostream& summary);

/// compute_vortex, then formats::write_results to config.output.
void run_vortex(const VortexConfig& config, std::ostream& summary);

}  // namespace gran::analysis
