#pragma once
// gran-sim --estimate: what a fresh run of a configuration will cost, from a short timed trial
// of the real engine at the requested N and state, before anything is written.

#include <cstdint>
#include <string>
#include <vector>

#include "gran/sim/simulation.hpp"

namespace gran::sim {

/// The trial's default length: wall seconds.
inline constexpr double default_trial_seconds = 2.0;

struct RunEstimate {
  SystemSize size;
  double trial_seconds = 0.0;                 ///< wall time of the trial
  std::int64_t trial_collisions = 0;          ///< from the lattice start
  bool trial_is_whole_run = false;            ///< the trial ran every collision of the run
  std::int64_t equilibration_collisions = 0;  ///< before frame 0 (--equilibrate N / 2)
  std::int64_t frames = 0;      ///< frames written (estimated for a stop by collisions)
  double collisions = 0.0;      ///< expected collisions since frame 0
  double collision_rate = 0.0;  ///< collisions per sigma/v0 (all N), at the trial's end
  double temperature = 0.0;     ///< at the trial's end, m v0^2
  double wall_seconds = 0.0;    ///< of the run: equilibration and recording
  /// --target-temperature without --kick: the calibration runs come first (at most
  /// calibration_runs of calibration_run_collisions each, about calibration_run_seconds each;
  /// 0 runs otherwise). The trial used the mean-field kick.
  int calibration_runs = 0;
  double calibration_run_collisions = 0.0;
  double calibration_run_seconds = 0.0;

  struct File {
    std::string collision_log;  ///< the --collision-log setting
    std::int64_t stride = 0;    ///< every stride-th collision logged, 0: none
    double collision_rows = 0.0;
    double bytes = 0.0;
  };
  std::vector<File> files;    ///< none, all, auto and the requested setting if another
  std::size_t requested = 0;  ///< the index in files of config.collision_log
};

/// The estimate of a fresh run of `config` (validated as gran-sim would, without -o; nothing is
/// written) from a trial of at most about `trial_seconds`. Throws std::invalid_argument naming
/// the option for a bad configuration.
RunEstimate estimate_run(const SimConfig& config, double trial_seconds = default_trial_seconds);

/// The lines gran-sim --estimate prints.
std::string estimate_report(const RunEstimate& estimate);

}  // namespace gran::sim
