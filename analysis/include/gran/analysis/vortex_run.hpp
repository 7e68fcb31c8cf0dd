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

#include "gran/formats/result_writer.hpp"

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
  bool lab_frame = false;         ///< --lab-frame: do not subtract each frame's mean velocity
  std::size_t threads = 1;        ///< --threads: worker threads per frame
  std::size_t error_blocks = 10;  ///< blocks of origin frames behind the error bars
  std::filesystem::path output;   ///< -o: .h5 or .csv
  bool ensemble = false;          ///< one set of tables per state (trajectory_pass.hpp)
  std::string command_line;       ///< stored as provenance
};

/// Computes every table without writing it. Throws formats::FormatError for bad files and
/// std::invalid_argument (naming the option) for bad options.
formats::ResultSet compute_vortex(const VortexConfig& config, std::ostream& summary);

/// compute_vortex, then formats::write_results to config.output.
void run_vortex(const VortexConfig& config, std::ostream& summary);

}  // namespace gran::analysis
