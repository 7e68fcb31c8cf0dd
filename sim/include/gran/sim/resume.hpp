#pragma once
// --resume: what a gran-sim file says about its run, and how the options given with --resume
// combine with it. A resume continues the stored run; the options given with it may only
//   - extend it: a stop (--frames, --duration, --collisions-per-particle) replaces the stored
//     one; a stop the file is already past is refused, one it has just reached does nothing;
//   - add --check-overlaps;
//   - repeat a stored value (the same --seed, -o FILE, ...).
// Any other option that differs from the stored run is refused, naming both values.

#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "gran/formats/parameters.hpp"
#include "gran/sim/simulation.hpp"

namespace gran::sim {

/// The stop's keys under /parameters, also under resume/<k>/ for each continuation.
inline constexpr std::string_view stop_frames_key = "stop/frames";
inline constexpr std::string_view stop_collisions_key = "stop/collisions_per_particle";

/// The stop a run was last asked for: its fresh run's, or that of its latest continuation.
struct StoredStop {
  std::int64_t frames = 0;               ///< frames in all; 0: the stop is by collisions
  double collisions_per_particle = 0.0;  ///< 2 C / N
};

/// Reads the latest stop from a file's parameters; `file` names errors.
StoredStop latest_stop(const formats::Parameters& parameters, const std::string& file);

/// Re-reads a stored configuration (/parameters/config, TOML) with the run-option table. The
/// checks that only new command lines get (new_run_check) are off: the values are the ones the
/// writing gran-sim accepted. Throws formats::FormatError naming the file.
SimConfig parse_stored_config(const std::string& text, const std::string& file);

/// The effective configuration (TOML text) stored in a gran-sim trajectory. Throws
/// formats::FormatError naming the file if it has none.
std::string stored_config(const std::filesystem::path& path);

/// The run stored in `path`: its configuration with the latest stop, output = path.
SimConfig stored_run(const std::filesystem::path& path);

/// A --resume invocation.
struct ResumeRequest {
  std::filesystem::path file;
  SimConfig given;                         ///< the options as parsed (defaults where not given)
  std::vector<std::string> given_options;  ///< long names ("--frames") of the run options given
};

/// The stored run with the request's options applied (see the top of this file); the command
/// line is the request's. Throws std::invalid_argument naming the option, its value and the
/// stored one, and how to proceed.
SimConfig merge_resume_options(const SimConfig& stored, const ResumeRequest& request);

/// Continues the run in request.file with the merged options (resume_simulation below).
RunSummary resume_simulation(const ResumeRequest& request, const RunControl& control = {});

}  // namespace gran::sim
