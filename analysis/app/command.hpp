#pragma once
// Each gran-analyze subcommand lives in its own <name>_command.cpp and registers itself on the
// top-level CLI11 app through one add_*_command function. The callback parses options into a
// config struct and makes one library call; errors propagate as exceptions and main maps them
// to exit codes (gran/formats/exit_code.hpp). The provenance's command line comes from the
// parsed subcommand (gran/formats/command_line.hpp).

#include <CLI/CLI.hpp>
#include <filesystem>
#include <string>
#include <vector>

#include "gran/analysis/pass_options.hpp"
#include "gran/analysis/trajectory_pass.hpp"
#include "gran/formats/cli_checks.hpp"
#include "gran/formats/command_line.hpp"

namespace gran::analysis::app {

/// The positional trajectory files (which must exist) and the -o result file of an analysis.
inline void add_inputs_and_output(CLI::App& sub, std::vector<std::filesystem::path>& inputs,
                                  std::filesystem::path& output, const std::string& inputs_help) {
  sub.add_option("FILE", inputs, inputs_help)->required()->check(formats::existing_input_file());
  sub.add_option("-o,--output", output, "result file: .h5 (HDF5) or .csv")->required();
}

/// --progress SECONDS and -q,--quiet (gran/formats/cli_checks.hpp) of a subcommand that reads
/// frames or collisions.
inline void add_progress_options(CLI::App& sub, formats::ProgressOptions& progress) {
  formats::add_progress_options(sub, progress,
                                "no progress line on stderr (warnings and errors still are)");
}

/// --threads N on an analysis, and with `partial` (analyses that select frames) --partial and
/// the hidden --merge-parts through which gran-analyze merge replays a part's command.
inline void add_pass_options(CLI::App& sub, PassOptions& pass, bool partial) {
  pass.threads = available_threads();
  sub.add_option("--threads", pass.threads,
                 "worker threads, each reading and computing its own contiguous piece of the\n"
                 "frames (default: the CPUs this process may use, e.g. a SLURM allocation); the\n"
                 "results have the same bits for any number")
      ->check(CLI::Range(std::size_t{1}, std::size_t{1024}))
      ->capture_default_str();
  if (!partial) return;
  sub.add_flag("--partial", pass.partial,
               "write the per-frame sums of the selected --frames (a partial result, .h5)\n"
               "instead of tables: parts of one analysis run as separate jobs (e.g. --frames\n"
               "0:300 and --frames 300:600) join with gran-analyze merge into the tables of\n"
               "one run over all their frames");
  sub.add_option("--merge-parts", pass.parts)->group("");
}

/// What the callback of an analysis records of its parsed command: the provenance's command
/// line and the arguments a partial result stores.
template <class Config>
void record_command(const CLI::App& sub, Config& config) {
  config.command_line = formats::effective_command_line(sub);
  config.pass.arguments = formats::effective_arguments(sub);
}

/// A subcommand that takes trajectory files and nothing else, e.g. info and validate.
inline CLI::App* add_files_subcommand(CLI::App& app, const std::string& name,
                                      const std::string& description,
                                      std::vector<std::string>& files) {
  CLI::App* sub = app.add_subcommand(name, description);
  sub->add_option("FILE", files, "trajectory files (H5MD)")
      ->required()
      ->check(formats::existing_input_file());
  return sub;
}

/// How a frame is drawn: the options snapshot and movie share (snapshot.hpp).
inline void add_drawing_options(CLI::App& sub, std::string& color, int& width) {
  sub.add_option("--color", color,
                 "sign-vx (black for v_x > 0, white for v_x <= 0), or a colour map with a "
                 "colour bar: vx, vy (v_x, v_y relative to the frame mean, v0) or speed "
                 "(|v - <v>|, v0)")
      ->capture_default_str();
  sub.add_option("--width", width, "box width in pixels, 16 to 20000 (the keys add to it)")
      ->capture_default_str();
}

// One add_<name>_command(CLI::App&) per subcommand, declared here, defined in <name>_command.cpp.
void add_info_command(CLI::App& app);
void add_validate_command(CLI::App& app);
void add_pressure_command(CLI::App& app);
void add_corr_command(CLI::App& app);
void add_structure_command(CLI::App& app);
void add_currents_command(CLI::App& app);
void add_collisions_command(CLI::App& app);
void add_vortex_command(CLI::App& app);
void add_snapshot_command(CLI::App& app);
void add_repack_command(CLI::App& app);
void add_movie_command(CLI::App& app);
void add_merge_command(CLI::App& app);

/// Every subcommand above, registered on `app` (main's, and the one merge replays a part's
/// command on).
void add_commands(CLI::App& app);

}  // namespace gran::analysis::app
