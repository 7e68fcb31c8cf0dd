#pragma once
// gran-analyze corr: reads trajectory files, runs VelocityCorrelation over the selected frames
// of each, forms block-average error bars and writes one result table per input file
// (data-schema/results/corr.md). The app only fills CorrConfig and calls run_corr.

#include <cstddef>
#include <filesystem>
#include <iosfwd>
#include <optional>
#include <string>
#include <vector>

#include "gran/analysis/pass_options.hpp"
#include "gran/analysis/velocity_correlation.hpp"
#include "gran/formats/progress.hpp"
#include "gran/formats/result_writer.hpp"

namespace gran::analysis {

struct CorrConfig {
  std::vector<std::filesystem::path> inputs;  ///< trajectory files, one result table each
  std::filesystem::path output;               ///< .h5 or .csv
  double dr = 0.5;                            ///< bin width, sigma
  std::optional<double> r_max;                ///< sigma; default min(Lx, Ly) / 2 per file
  std::string frames = ":";                   ///< --frames start:stop:step
  CorrelationMethod method = CorrelationMethod::automatic;
  bool lab_frame = false;
  std::size_t blocks = 10;  ///< blocks for the error bars (at most one per frame)
  bool ensemble = false;    ///< one table per state (trajectory_pass.hpp, PassConfig::ensemble)
  formats::ProgressOptions progress;  ///< --progress / --quiet (gran/formats/progress.hpp)
  PassOptions pass;                   ///< --threads, --partial, merge (pass_options.hpp)
  std::string command_line;
};

/// The result set run_corr writes (nothing written); summary lines on `summary`.
[[nodiscard]] formats::ResultSet corr_results(const CorrConfig& config, std::ostream& summary);

/// Runs the analysis and writes config.output; prints a short summary to `summary`.
/// Throws formats::FormatError for bad files, std::invalid_argument for bad options.
void run_corr(const CorrConfig& config, std::ostream& summary);

}  // namespace gran::analysis
