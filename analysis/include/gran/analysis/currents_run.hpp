#pragma once
// gran-analyze currents: reads trajectory files, runs CurrentCorrelation over the selected
// frames of each, fits the shear viscosity per shell and writes two result tables per input
// file (data-schema/results/currents.md). The app only fills CurrentsConfig and calls
// run_currents.

#include <cstddef>
#include <filesystem>
#include <iosfwd>
#include <optional>
#include <string>
#include <vector>

#include "gran/analysis/current_correlation.hpp"
#include "gran/analysis/pass_options.hpp"
#include "gran/formats/progress.hpp"
#include "gran/formats/result_writer.hpp"

namespace gran::analysis {

struct CurrentsConfig {
  std::vector<std::filesystem::path> inputs;  ///< trajectory files, one pair of tables each
  std::filesystem::path output;               ///< .h5 or .csv
  std::size_t wave_vectors = 20;              ///< --wave-vectors
  std::optional<double> k_max;                ///< --kmax, 1/sigma (excludes --wave-vectors)
  std::optional<double> max_lag;              ///< --max-lag, sigma/v0
  std::optional<double> fit_until;            ///< --fit-until, sigma/v0
  std::string frames = ":";                   ///< --frames start:stop:step
  bool lab_frame = false;
  std::size_t blocks = 10;            ///< blocks of time origins for the error bars
  bool ensemble = false;              ///< one pair of tables per state (trajectory_pass.hpp)
  formats::ProgressOptions progress;  ///< --progress / --quiet (gran/formats/progress.hpp)
  PassOptions pass;                   ///< --threads, --partial, merge (pass_options.hpp)
  std::string command_line;
};

/// The tables `currents` (one row per shell and lag) and `viscosity` (one row per shell) of
/// an accumulated CurrentCorrelation and its result `r`, unnamed, with the attributes that
/// describe the computation (the caller adds the input's).
std::vector<formats::ResultTable> current_correlation_tables(const CurrentCorrelation& cc,
                                                             const CurrentCorrelationResult& r);

/// Runs the analysis and writes config.output; prints a short summary to `summary`.
/// Throws formats::FormatError for bad files, std::invalid_argument for bad options.
void run_currents(const CurrentsConfig& config, std::ostream& summary);
/// The same tables without writing config.output.
[[nodiscard]] formats::ResultSet currents_results(const CurrentsConfig& config,
                                                  std::ostream& summary);

}  // namespace gran::analysis
