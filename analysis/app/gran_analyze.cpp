// gran-analyze: analyses of gran trajectory files. Thin: every subcommand is registered from its
// own file; main only maps exceptions to exit codes.

#include <sys/prctl.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <iostream>
#include <stdexcept>

#include "command.hpp"
#include "gran/formats/cli_checks.hpp"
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
  _exit(gran::formats::exit_status(signal == SIGINT
                                       ? gran::formats::ExitCode::interrupted_sigint
                                       : gran::formats::ExitCode::interrupted_sigterm));
}

void install_signal_handlers() {
  for (const int signal : {SIGINT, SIGTERM}) std::signal(signal, on_signal);
}

// HDF5 trusts some sizes it reads from a file: a damaged global heap makes it copy past its
// buffers while converting a variable-length string, and no check of ours runs first. So the
// command runs in a child process, and a child killed by a fault is reported here as a damaged
// input (exit 3) instead of a crash. SIGINT from the terminal reaches both processes; SIGTERM
// sent to this one is passed on.
volatile pid_t command_process = 0;
extern "C" void forward_signal(int signal) {
  if (command_process > 0) kill(command_process, signal);
}

bool is_fault(int signal) {
  return signal == SIGSEGV || signal == SIGBUS || signal == SIGFPE || signal == SIGILL ||
         signal == SIGABRT;
}

/// The arguments that name existing regular files: the inputs the crashed command was reading
/// (not the result file of -o, which may be left from an earlier run).
std::string input_files(int argc, char** argv) {
  std::string files;
  int count = 0;
  for (int k = 1; k < argc; ++k) {
    if (std::strcmp(argv[k], "-o") == 0 || std::strcmp(argv[k], "--output") == 0) {
      ++k;
      continue;
    }
    struct stat info {};
    if (stat(argv[k], &info) == 0 && S_ISREG(info.st_mode)) {
      files += (count++ > 0 ? ", " : "") + std::string(argv[k]);
    }
  }
  return count > 1 ? "one of " + files : files;
}

/// Runs the command in a child; returns its exit status, or bad_data if a fault killed it.
/// Returns -1 in the child, which then runs the command itself.
int supervise(int argc, char** argv) {
  const pid_t parent = getpid();
  const pid_t child = fork();
  if (child == 0) {
    // The command dies with its supervisor: a harness that kills gran-analyze after a timeout
    // must not leave the command running.
    prctl(PR_SET_PDEATHSIG, SIGKILL);
    if (getppid() != parent) _exit(128 + SIGKILL);
  }
  if (child <= 0) return -1;  // the child (or no fork possible: run unsupervised)
  command_process = child;
  for (const int signal : {SIGINT, SIGTERM}) std::signal(signal, forward_signal);
  int status = 0;
  while (waitpid(child, &status, 0) < 0) {
    if (errno != EINTR) return gran::formats::exit_status(gran::formats::ExitCode::internal_error);
  }
  if (WIFEXITED(status)) return WEXITSTATUS(status);
  const int signal = WTERMSIG(status);
  if (!is_fault(signal)) return 128 + signal;
  std::cerr << "gran-analyze: error: " << input_files(argc, argv)
            << ": damaged HDF5 metadata: the HDF5 library stopped with signal " << signal << " ("
            << strsignal(signal) << ") while reading it; the file cannot be read\n";
  return gran::formats::exit_status(gran::formats::ExitCode::bad_data);
}

}  // namespace

namespace gran::analysis::app {

void add_commands(CLI::App& app) {
  add_info_command(app);
  add_validate_command(app);
  add_pressure_command(app);
  add_corr_command(app);
  add_structure_command(app);
  add_currents_command(app);
  add_collisions_command(app);
  add_vortex_command(app);
  add_snapshot_command(app);
  add_repack_command(app);
  add_movie_command(app);
  add_merge_command(app);
}

}  // namespace gran::analysis::app

int main(int argc, char** argv) {
  using namespace gran::analysis::app;
  using gran::formats::exit_status;
  using gran::formats::ExitCode;
  gran::formats::open_closed_standard_streams();
  if (const int status = supervise(argc, argv); status >= 0) return status;
  install_signal_handlers();
  CLI::App app{
      "gran-analyze: analyses of gran trajectory files (H5MD).\n"
      "Units throughout: lengths in sigma (disk diameter), velocities in v0, time in sigma/v0,\n"
      "temperature in m v0^2 (per degree of freedom)."};
  app.set_version_flag("--version", std::string(gran::formats::software_version) + " (" +
                                        gran::formats::git_commit + ")");
  app.require_subcommand(1);
  add_commands(app);

  std::string subcommand = "gran-analyze";
  try {
    gran::formats::refuse_unknown_options(app, argc, argv);
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0)
      return exit_status(app.exit(e) == 0 ? ExitCode::ok : ExitCode::usage);
    for (const auto* sub : app.get_subcommands()) subcommand += " " + sub->get_name();
    std::cerr << subcommand << ": error: " << e.what() << " (--help explains the options)\n";
    return exit_status(ExitCode::usage);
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
