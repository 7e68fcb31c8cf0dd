#pragma once
// Each gran-analyze subcommand lives in its own <name>_command.cpp and registers itself on the
// top-level CLI11 app through one add_*_command function. The callback parses options into a
// config struct and makes one library call; errors propagate as exceptions and main maps them
// to exit codes (exit_codes below).

#include <CLI/CLI.hpp>

namespace gran::analysis::app {

/// Exit codes shared by every gran-analyze subcommand.
enum ExitCode : int {
  exit_ok = 0,
  exit_internal_error = 1,
  exit_usage = 2,     ///< bad command line or parameter value
  exit_bad_data = 3,  ///< an input file does not hold what is needed, or fails validation
};

// One add_<name>_command(CLI::App&) per subcommand, declared here, defined in <name>_command.cpp.
void add_info_command(CLI::App& app);
void add_validate_command(CLI::App& app);
void add_pressure_command(CLI::App& app);
void add_corr_command(CLI::App& app);
void add_collisions_command(CLI::App& app);
void add_vortex_command(CLI::App& app);
void add_snapshot_command(CLI::App& app);

}  // namespace gran::analysis::app
