// gran-analyze: analyses of gran trajectory files. Thin: every subcommand is registered from its
// own file; main only maps exceptions to exit codes.

#include <unistd.h>

#include <csignal>
#include <cstdio>
#include <cstring>
#include <iostream>
#include <stdexcept>

#include "command.hpp"
#include "gran/formats/error.hpp"
#include "gran/formats/exit_code.hpp"
#include "gran/formats/version.hpp"

namespace {

// Analyses hold no state worth saving and write results under a temporary name that is renamed
// when complete, so a signal ends the process at once: exit 128 + signal, with a message.
extern "C" void on_signal(int signal) {
  const char* text = signal == SIGINT ? "gran-analyze: stopped by SIGINT, no result written\n"
                                      : "gran-analyze: stopped by SIGTERM, no result written\n";
  (void)!write(STDERR_FILENO, text, std::strlen(text));
  _exit(gran::formats::exit_status(signal == SIGINT ? gran::formats::ExitCode::interrupted_sigint
                                                    : gran::formats::ExitCode::interrupted_sigterm));
}

void install_signal_handlers() {
  for (const int signal : {SIGINT, SIGTERM}) std::signal(signal, on_signal);
}

}  // namespace

int main(int argc, char** argv) {
  using namespace gran::analysis::app;
  using gran::formats::ExitCode;
  using gran::formats::exit_status;
  install_signal_handlers();
  CLI::App app{
      "gran-analyze: analyses of gran trajectory files (H5MD).\n"
      "Units throughout: lengths in sigma (disk diameter), velocities in v0, time in sigma/v0,\n"
      "temperature in m v0^2 (per degree of freedom)."};
  app.set_version_flag("--version", std::string(gran::formats::software_version) + " (" +
                                        gran::formats::git_commit + ")");
  app.require_subcommand(1);
  add_info_command(app);
  add_validate_command(app);
  add_pressure_command(app);
  add_corr_command(app);
  add_structure_command(app);
  add_collisions_command(app);
  add_vortex_command(app);
  add_snapshot_command(app);

  std::string subcommand = "gran-analyze";
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return exit_status(app.exit(e) == 0 ? ExitCode::ok : ExitCode::usage);
  } catch (const gran::formats::FormatError& e) {
    for (const auto* sub : app.get_subcommands()) subcommand += " " + sub->get_name();
    std::cerr << subcommand << ": error: " << e.what() << '\n';
    return exit_status(ExitCode::bad_data);
  } catch (const std::invalid_argument& e) {
    for (const auto* sub : app.get_subcommands()) subcommand += " " + sub->get_name();
    std::cerr << subcommand << ": error: " << e.what() << '\n';
    return exit_status(ExitCode::usage);
  } catch (const std::exception& e) {
    for (const auto* sub : app.get_subcommands()) subcommand += " " + sub->get_name();
    std::cerr << subcommand << ": internal error: " << e.what() << '\n';
    return exit_status(ExitCode::internal_error);
  }
  return exit_status(ExitCode::ok);
}
