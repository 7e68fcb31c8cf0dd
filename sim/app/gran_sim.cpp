// gran-sim: event-driven simulation of inelastic hard disks. Thin: CLI11 -> SimConfig (or a
// ResumeRequest) -> one library call; main maps the outcome and exceptions to exit codes.

#include <csignal>
#include <iostream>
#include <memory>
#include <stdexcept>

#include "gran/formats/cli_checks.hpp"
#include "gran/formats/command_line.hpp"
#include "gran/formats/error.hpp"
#include "gran/formats/exit_code.hpp"
#include "gran/formats/progress.hpp"
#include "gran/formats/version.hpp"
#include "gran/sim/options.hpp"
#include "gran/sim/resume.hpp"
#include "gran/sim/run_estimate.hpp"
#include "gran/sim/run_report.hpp"
#include "gran/sim/simulation.hpp"

namespace {

using gran::formats::exit_status;
using gran::formats::ExitCode;

volatile std::sig_atomic_t interrupt_signal = 0;
extern "C" void on_signal(int signal) {
  interrupt_signal = signal;
}

void install_signal_handlers() {
  struct sigaction action {};
  action.sa_handler = on_signal;
  sigemptyset(&action.sa_mask);
  sigaction(SIGINT, &action, nullptr);
  sigaction(SIGTERM, &action, nullptr);
}

// A resumed run takes its stored options, so its provenance is the invocation as typed (the
// defaults of options it did not give never applied to it).
std::string typed_command_line(int argc, char** argv) {
  std::string out;
  for (int i = 0; i < argc; ++i) {
    if (i > 0) out += ' ';
    out += argv[i];
  }
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  using namespace gran::sim;
  gran::formats::open_closed_standard_streams();
  CLI::App cli{
      "gran-sim: event-driven simulation of inelastic hard disks in a periodic square box.\n"
      "Units: diameter sigma = 1, mass m = 1, velocities in v0 (the restitution scale), time in\n"
      "sigma/v0, temperature in m v0^2 per degree of freedom. Writes an H5MD trajectory with\n"
      "frames at fixed time intervals, per-interval observables and a checkpoint per frame.\n"
      "Example: gran-sim --particles 1762 --packing 0.5 --restitution paper --forcing none \\\n"
      "           --frames 100 --frame-interval 1.0 --seed 7 -o run.h5md"};
  cli.footer(
      "Exit codes: 0 done, 1 other error (e.g. the disk is full: the finished frames are kept;\n"
      "continue with --resume FILE where there is space), 2 bad option or missing input file\n"
      "(also: an output another gran-sim is writing), 3 bad file, 4 inelastic collapse (the\n"
      "simulated time stopped advancing; the finished frames, if any, are kept), 128 + signal\n"
      "when stopped by SIGINT/SIGTERM (the frame in progress is discarded, the finished ones\n"
      "are kept; continue with --resume FILE).\n"
      "The output appears once frame 0 is complete; until then it is OUTPUT.partial, which a\n"
      "gran-sim killed before then leaves behind; the next fresh run to that output removes\n"
      "it and says so. While it runs, gran-sim holds the lock OUTPUT.lock: a second gran-sim,\n"
      "--overwrite or --resume of that output refuses, naming the pid and host of the first.");
  cli.set_version_flag("--version", std::string(gran::formats::software_version) + " (" +
                                        gran::formats::git_commit + ")");
  SimConfig config;
  std::string resume;
  gran::formats::ProgressOptions progress;
  bool estimate = false;
  const std::vector<CLI::Option*> run_options = add_run_options(cli, config);
  cli.set_config("--config", "", "read options from a TOML file (command line wins)");
  cli.config_formatter(std::make_shared<gran::formats::DashedConfig>(cli));
  cli.add_option("--resume", resume,
                 "continue FILE from its last complete frame with its stored parameters, bit for "
                 "bit the uninterrupted run. A new --frames / --duration / "
                 "--collisions-per-particle beyond the file's last frame extends the run; one "
                 "the file has reached does nothing (said on stderr), one it is past is refused. "
                 "Any other option must repeat the stored value (--check-overlaps may be added)")
      ->check(gran::formats::existing_input_file());
  cli.add_flag("--estimate", estimate,
               "print what the run would cost - collisions, wall time on this machine, file "
               "size for each --collision-log - from a timed trial of the engine at this N and "
               "state (at most about 2 s), and write nothing (-o may be left out)")
      ->configurable(false)
      ->excludes("--resume");
  gran::formats::add_progress_options(
      cli, progress,
      "no progress line and no notes on stderr; the line saying how the run ended only when "
      "it did not simply finish");

  try {
    gran::formats::refuse_unknown_options(cli, argc, argv);
    cli.parse(argc, argv);
  } catch (const std::invalid_argument& e) {
    std::cerr << "gran-sim: error: " << e.what() << '\n';
    return exit_status(ExitCode::usage);
  } catch (const CLI::ConfigError& e) {
    std::cerr << "gran-sim: error: --config " << cli.get_config_ptr()->as<std::string>() << ": "
              << e.what() << '\n';
    return exit_status(ExitCode::usage);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0)
      return exit_status(cli.exit(e) == 0 ? ExitCode::ok : ExitCode::usage);
    std::cerr << "gran-sim: error: " << e.what() << " (--help explains the options)\n";
    return exit_status(ExitCode::usage);
  }

  if (estimate) {
    try {
      std::cout << estimate_report(estimate_run(config));
    } catch (const std::invalid_argument& e) {
      std::cerr << "gran-sim: error: " << e.what() << '\n';
      return exit_status(ExitCode::usage);
    } catch (const std::exception& e) {
      std::cerr << "gran-sim: error: " << e.what() << '\n';
      return exit_status(ExitCode::internal_error);
    }
    return exit_status(ExitCode::ok);
  }

  const bool quiet = !progress.enabled;
  gran::formats::ProgressMeter meter(progress, "gran-sim: ");
  RunControl control;
  control.interrupt = &interrupt_signal;
  if (!quiet) {
    control.progress = [&meter](const Progress& p) {
      if (meter.due()) meter.show(progress_line(p));
    };
    control.message = [&meter](const std::string& line) {
      meter.clear();
      std::cerr << "gran-sim: " << line << '\n';
    };
  }
  install_signal_handlers();

  const std::string file = resume.empty() ? config.output.string() : resume;
  try {
    RunSummary summary;
    if (resume.empty()) {
      config.command_line = gran::formats::effective_command_line(cli);
      config.config_text = cli.config_to_str(true, false);
      summary = run_simulation(config, control);
    } else {
      config.command_line = typed_command_line(argc, argv);
      ResumeRequest request{resume, config, {}};
      for (const CLI::Option* option : run_options) {
        if (option->count() > 0) request.given_options.push_back(option->get_name());
      }
      summary = resume_simulation(request, control);
    }
    meter.clear();
    // Said even under --quiet unless the run simply did what was asked.
    if (!quiet || !finished(summary) || !summary.nothing_to_do.empty()) {
      std::cerr << "gran-sim: " << outcome_line(summary, file) << '\n';
    }
    if (!summary.collapse.empty()) return exit_status(ExitCode::collapse);
    if (summary.interrupted_by == SIGINT) return exit_status(ExitCode::interrupted_sigint);
    if (summary.interrupted_by == SIGTERM) return exit_status(ExitCode::interrupted_sigterm);
  } catch (const std::invalid_argument& e) {
    meter.clear();
    std::cerr << "gran-sim: error: " << e.what() << '\n';
    return exit_status(ExitCode::usage);
  } catch (const gran::formats::FormatError& e) {
    meter.clear();
    std::cerr << "gran-sim: error: " << e.what() << '\n';
    return exit_status(ExitCode::bad_data);
  } catch (const std::exception& e) {
    meter.clear();
    std::cerr << "gran-sim: error: " << e.what() << '\n';
    return exit_status(ExitCode::internal_error);
  }
  return exit_status(ExitCode::ok);
}
