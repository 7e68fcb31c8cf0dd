#pragma once
// gran-analyze pressure: reads the per-interval observables of one or more trajectory files,
// discards the transient, estimates P, T, Z, e_eff, G, omega and G_omega per run (pressure.hpp),
// optionally fits G = a + b log2(L / L0) over the runs (log_fit.hpp, fit_range.hpp), writes the
// result file and prints a summary. Layout of the result: data-schema/results/pressure.md.

#include <Eigen/Core>
#include <cmath>
#include <cstddef>
#include <filesystem>
#include <optional>
#include <ostream>
#include <string>
#include <vector>

#include "gran/analysis/fit_range.hpp"
#include "gran/analysis/frame_range.hpp"
#include "gran/analysis/log_fit.hpp"
#include "gran/analysis/pressure.hpp"
#include "gran/formats/progress.hpp"
#include "gran/formats/result_writer.hpp"

namespace gran::analysis {

/// Reference values printed and stored beside the measurement (docs/physics.md, paper Fig. 2).
namespace pressure_reference {
inline constexpr double elastic_g = 1.55318;  ///< hard disks at nu = 0.5, Kolafa & Rottner 2006
inline constexpr double elastic_z = 4.10636;
/// The densest packing fraction at which elastic hard disks are a stable fluid (the liquid
/// side of the liquid-hexatic coexistence); no elastic reference is given above it.
inline constexpr double fluid_limit = 0.70;
/// Z of elastic hard disks at packing fraction nu, Liu's equation of state for the stable
/// fluid (docs/physics.md); NaN above `fluid_limit` or below 0.
inline double elastic_z_at(double nu) {
  if (!(nu >= 0.0 && nu <= fluid_limit)) return std::nan("");
  const double nu2 = nu * nu;
  return (1.0 + nu2 / 8.0 + nu2 * nu / 18.0 - 4.0 * nu2 * nu2 / 21.0) / ((1.0 - nu) * (1.0 - nu));
}
/// G of elastic hard disks at nu: Z = 1 + 2 G for e = 1 (paper eq. 4).
inline double elastic_g_at(double nu) {
  return (elastic_z_at(nu) - 1.0) / 2.0;
}
inline constexpr double paper_l0 = 52.0;    ///< sigma, the paper's smallest box
inline constexpr double paper_all_a = 1.3;  ///< fit to all four boxes
inline constexpr double paper_all_b = -0.04;
inline constexpr double paper_largest3_a = 1.295;  ///< fit to the three largest boxes
inline constexpr double paper_largest3_b = -0.038;
}  // namespace pressure_reference

struct PressureConfig {
  std::vector<std::filesystem::path> inputs;
  /// Time discarded from the start of each run, sigma / v0, counted from its first frame;
  /// nullopt: automatic detection (detect_transient).
  std::optional<double> skip;
  /// --frames start:stop:step: the window is these frames of each file (indices as in every
  /// command, negative from the end), its samples the intervals between consecutive selected
  /// frames; no transient is detected or skipped. nullopt: the frames from the transient's end
  /// (`skip`) to the last. Excludes `skip`.
  std::optional<std::string> frames;
  /// Blocks per run (per seed under --ensemble) for the error bars, or
  /// PressureEstimator::automatic_blocks.
  std::size_t blocks = 10;
  /// --ensemble: files of one state (trajectory_pass.hpp, state_parameters) are one run whose
  /// seeds add their windows as further series.
  bool ensemble = false;
  formats::ProgressOptions progress;  ///< --progress / --quiet (gran/formats/progress.hpp)
  bool fit = false;
  std::vector<std::string> fit_ranges;  ///< FitRange specifications; empty with fit: {"all"}
  std::optional<double> l0;             ///< sigma; nullopt: the smallest L among the runs
  std::filesystem::path output;         ///< .h5 or .csv
  std::string command_line;             ///< the effective invocation (provenance)
};

/// One file's averaging window.
struct PressureWindow {
  std::filesystem::path source;
  std::size_t first_frame = 0;  ///< the window starts at this frame (it adds no interval)
  std::size_t last_frame = 0;   ///< and ends at this one
  std::size_t frame_count = 0;  ///< frames in the file
  std::string frame_selection;  ///< --frames as given (start:stop:step); empty without
  double first_time = 0.0;      ///< time of frame 0, sigma / v0
  double window_start = 0.0;    ///< time of first_frame, sigma / v0
  double window_end = 0.0;      ///< time of last_frame, sigma / v0
  std::size_t intervals = 0;    ///< samples in the window: intervals between its frames
  bool skip_automatic = false;
  double drift_statistic = 0.0;  ///< automatic detection only: see TransientDetection
  double trend_statistic = 0.0;  ///< the same
};

/// One run analyzed: one input file, or under --ensemble the seeds of one state.
struct PressureRun {
  std::string schema_version;  ///< of the (first) input file; empty for foreign files
  PressureSystem system;
  double box_edge = 0.0;              ///< L = sqrt(Lx Ly), sigma
  double packing_fraction = 0.0;      ///< nu = N pi sigma^2 / (4 A)
  std::vector<PressureWindow> seeds;  ///< one per file, in command-line order
  PressureResult result;

  /// The seeds' files, separated by spaces.
  [[nodiscard]] std::string sources() const;
};

struct PressureFit {
  FitRange range;
  std::vector<std::size_t> runs;  ///< indices into PressureReport::runs, increasing L
  LogFit fit;
};

struct PressureReport {
  std::vector<PressureRun> runs;
  std::vector<PressureFit> fits;
};

/// Analyzes one file over the frames `frames` if given (PressureConfig::frames; `skip` must
/// then be nullopt), else from the end of its transient on. Throws formats::FormatError if the
/// file lacks an observable this needs (naming the dataset), holds inconsistent or negative
/// interval sums, or never reaches a steady state; std::invalid_argument for options the file
/// cannot satisfy (--skip beyond the end, --frames outside the file or of one frame, too few
/// frames for the blocks).
PressureRun analyze_pressure_file(const std::filesystem::path& path, std::optional<double> skip,
                                  std::size_t blocks,
                                  const std::optional<FrameRange>& frames = std::nullopt);

/// Analyzes the seeds `paths` of one state as one run: each seed's own window (its own
/// transient discarded, or the same `frames` of each) is added as a further series of the
/// estimator. Throws as analyze_pressure_file.
PressureRun analyze_pressure_ensemble(const std::vector<std::filesystem::path>& paths,
                                      std::optional<double> skip, std::size_t blocks,
                                      const std::optional<FrameRange>& frames = std::nullopt);

/// Fits G over the runs for every range in options (none unless options.fit).
std::vector<PressureFit> fit_pressure_runs(const std::vector<PressureRun>& runs,
                                           const PressureConfig& options);

/// The result file's content (data-schema/results/pressure.md).
formats::ResultSet pressure_results(const PressureReport& report, const PressureConfig& options);

/// The warnings of the human summary: one per run whose error bars have not converged with the
/// block length ("warning: the error bars of ... run<i>/blocking ..."), one per fit over such
/// runs. Without a trailing newline; the Python module raises them as Python warnings.
std::vector<std::string> pressure_warnings(const PressureReport& report);

/// Human summary: one line per run, the fits beside the paper's and the elastic reference.
void print_pressure_report(const PressureReport& report, const PressureConfig& options,
                           std::ostream& out);

/// Checks the options, analyzes every input and fits; writes nothing. Throws as run_pressure.
PressureReport compute_pressure(const PressureConfig& options);

/// The whole subcommand: analyze every input, fit, write options.output, print the summary.
PressureReport run_pressure(const PressureConfig& options, std::ostream& out);

}  // namespace gran::analysis
