#pragma once
// gran-analyze structure: reads trajectory files, runs StructureFactor over the selected frames
// of each, forms block-average error bars and writes one result table per input file
// (data-schema/results/structure.md). The app only fills StructureConfig and calls
// run_structure.

#include <cstddef>
#include <filesystem>
#include <iosfwd>
#include <numbers>
#include <optional>
#include <string>
#include <vector>

#include "gran/analysis/pass_options.hpp"
#include "gran/analysis/structure_factor.hpp"
#include "gran/formats/progress.hpp"
#include "gran/formats/result_writer.hpp"

namespace gran::analysis {

struct StructureConfig {
  std::vector<std::filesystem::path> inputs;  ///< trajectory files, one result table each
  std::filesystem::path output;               ///< .h5 or .csv
  std::optional<double> dk;                   ///< 1/sigma; default 2 pi / min(Lx, Ly) per file
  double k_max = 2.0 * std::numbers::pi;      ///< 1/sigma
  std::string frames = ":";                   ///< --frames start:stop:step
  StructureFactorMethod method = StructureFactorMethod::automatic;
  bool lab_frame = false;
  std::size_t blocks = 10;            ///< blocks for the error bars (at most one per frame)
  bool ensemble = false;              ///< one table per state (trajectory_pass.hpp, group_by_state)
  formats::ProgressOptions progress;  ///< --progress / --quiet (gran/formats/progress.hpp)
  PassOptions pass;                   ///< --threads, --partial, merge (pass_options.hpp)
  std::string command_line;
};

/// Runs the analysis and writes config.output; prints a short summary to `summary`.
/// Throws formats::FormatError for bad files, std::invalid_argument for bad options.
void run_structure(const StructureConfig& config, std::ostream& summary);
/// The same tables without writing config.output.
[[nodiscard]] formats::ResultSet structure_results(const StructureConfig& config,
                                                   std::ostream& summary);

}  // namespace gran::analysis
