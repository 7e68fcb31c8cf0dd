#pragma once
// Each gran-analyze subcommand lives in its own <name>_command.cpp and registers itself on the
// top-level CLI11 app through one add_*_command function. The callback parses options into a
// config struct and makes one library call; errors propagate as exceptions and main maps them
// to exit codes (gran/formats/exit_code.hpp). The provenance's command line comes from the
// parsed subcommand (gran/formats/command_line.hpp).

#include <CLI/CLI.hpp>

#include "gran/formats/command_line.hpp"

namespace gran::analysis::app {

// One add_<name>_command(CLI::App&) per subcommand, declared here, defined in <name>_command.cpp.
void add_info_command(CLI::App& app);
void add_validate_command(CLI::App& app);
void add_pressure_command(CLI::App& app);
void add_corr_command(CLI::App& app);
void add_collisions_command(CLI::App& app);
void add_vortex_command(CLI::App& app);
void add_snapshot_command(CLI::App& app);

}  // namespace gran::analysis::app
