#include "gran/sim/simulation.hpp"

#include <unistd.h>

#include <cmath>
#include <numbers>
#include <sstream>
#include <stdexcept>
#include <string>

#include "accelerated_driver.hpp"
#include "driver.hpp"
#include "gran/formats/error.hpp"
#include "gran/formats/output_lock.hpp"
#include "gran/formats/parameter_keys.hpp"
#include "gran/formats/trajectory_reader.hpp"
#include "gran/sim/motion.hpp"
#include "gran/sim/white_noise_calibration.hpp"
#include "temperature_report.hpp"

namespace gran::sim {

namespace {

constexpr double close_packing = 0.9069;  // pi / (2 sqrt 3), hexagonal close packing
constexpr double minimum_box = 4.0;       // sigma: at least three cells of side >= sigma

std::string number(double x) {
  std::ostringstream s;
  s.precision(10);
  s << x;
  return s.str();
}

void check_output(const std::filesystem::path& output) {
  if (output.empty()) throw std::invalid_argument("-o: an output file is required");
  std::error_code ec;
  if (std::filesystem::is_directory(output, ec)) {
    throw std::invalid_argument("-o " + output.string() + ": is a directory");
  }
  std::filesystem::path dir = output.parent_path();
  if (dir.empty()) dir = ".";
  if (!std::filesystem::is_directory(dir, ec)) {
    throw std::invalid_argument("-o " + output.string() + ": directory " + dir.string() +
                                " does not exist");
  }
  if (::access(dir.c_str(), W_OK) != 0) {
    throw std::invalid_argument("-o " + output.string() + ": directory " + dir.string() +
                                " is not writable");
  }
}

driver::RunPlan make_plan(const SimConfig& config, Forcing& forcing) {
  return driver::make_plan(config, validate(config), forcing);
}

/// A refused write (a full disk) with the way on: the frames kept can be continued.
[[noreturn]] void rethrow_with_resume_hint(const formats::WriteError& error) {
  if (error.frames_kept() == 0) throw error;
  throw formats::WriteError(error.file(),
                            error.reason() + "; continue the run with gran-sim --resume " +
                                error.file() +
                                " where there is space (on this disk once space "
                                "is freed, or on another)",
                            error.frames_kept());
}

/// Runs `plan` with the motion its bath needs; a refused write says how to continue.
template <class Run, class RunAccelerated>
RunSummary dispatch(const driver::RunPlan& plan, Run&& run_ballistic,
                    RunAccelerated&& run_accelerated) {
  try {
    if (plan.forcing->uses_acceleration()) return run_accelerated(plan);
    return run_ballistic(plan);
  } catch (const formats::WriteError& error) {
    rethrow_with_resume_hint(error);
  }
}

/// A restitution parameter the model does not use is refused, not ignored: --beta and --v0
/// shape only the paper's e(u), and elastic disks have no --epsilon. Fresh runs only, so that a
/// file written before this check still resumes.
void refuse_unused_restitution_options(const SimConfig& config) {
  const SimConfig defaults;
  const std::string& model = config.restitution;
  const auto refuse = [&model](const char* option) {
    throw std::invalid_argument(std::string(option) + ": not used by --restitution " + model);
  };
  if (model != "paper" && config.beta != defaults.beta) refuse("--beta");
  if (model != "paper" && config.v0 != defaults.v0) refuse("--v0");
  if (model == "elastic" && config.epsilon != defaults.epsilon) refuse("--epsilon");
}

/// What a fresh run checks beyond validate(), under the output's lock: a seed the file holds
/// exactly, and an output it may write. A `.partial` beside the output is what a gran-sim
/// killed before frame 0 was complete left (the file is built under that name and renamed
/// after frame 0; no running writer has it, since this run holds the lock): it is removed.
void prepare_fresh_run(const SimConfig& config, const RunControl& control) {
  if (config.seed > max_seed) {
    throw std::invalid_argument("--seed: expected an integer 0 .. " + std::to_string(max_seed) +
                                " (2^63 - 1), found " + std::to_string(config.seed));
  }
  refuse_unused_restitution_options(config);
  driver::check_new_output(config);
  std::filesystem::path partial = config.output;
  partial += ".partial";
  std::error_code ec;
  if (!std::filesystem::exists(partial, ec)) return;
  if (!std::filesystem::is_regular_file(partial, ec) || !std::filesystem::remove(partial, ec)) {
    throw std::invalid_argument("-o " + config.output.string() + ": cannot remove " +
                                partial.string() + ", left by a gran-sim killed before frame 0" +
                                (ec ? " (" + ec.message() + ")" : std::string()) +
                                "; remove it by hand");
  }
  if (control.message) {
    control.message("removed " + partial.string() +
                    ", left by a gran-sim killed before frame 0 of " + config.output.string());
  }
}

/// Takes the lock of `output` for the whole run (data-schema/on-disk.md, "One writer per
/// output"), or refuses (std::invalid_argument, starting with `option`) naming the gran-sim that
/// holds it; `instead` says what the user can do.
formats::OutputLock lock_output(const std::filesystem::path& output, const std::string& option,
                                const std::string& instead, const RunControl& control) {
  try {
    formats::OutputLock lock = formats::OutputLock::acquire(output);
    if (!lock.enforced() && control.message) {
      control.message("warning: " + lock.lock_file().string() + ": " + lock.why_not() +
                      "; nothing stops another gran-sim from writing " + output.string() +
                      " at the same time");
    }
    return lock;
  } catch (const formats::OutputBusy& busy) {
    const long pid = busy.holder().pid;
    throw std::invalid_argument(
        option + ": another gran-sim (" + busy.holder().describe() + ") is writing " +
        output.string() + " and holds its lock " + busy.lock_file().string() + "; " + instead +
        (pid > 0 ? " (kill -INT " + std::to_string(pid) + " stops it, keeping every finished frame)"
                 : std::string()));
  }
}

void report_temperature(const RunSummary& summary, const std::filesystem::path& output,
                        const RunControl& control) {
  if (!control.message || summary.interrupted_by != 0 || !summary.collapse.empty()) return;
  const std::string line = temperature_report(output);
  if (!line.empty()) control.message(line);
}

}  // namespace

SystemSize validate(const SimConfig& config) {
  const SystemSize size = validate_parameters(config);
  check_output(config.output);
  return size;
}

SystemSize validate_parameters(const SimConfig& config) {
  SystemSize size;
  if (!(config.packing > 0.0 && config.packing < close_packing)) {
    throw std::invalid_argument("--packing: expected 0 < nu < 0.9069 (close packing), found " +
                                number(config.packing));
  }
  const bool by_count = config.particles != 0;
  const bool by_box = config.box != 0.0;
  if (by_count == by_box) {
    throw std::invalid_argument("--particles / --box: give exactly one of them");
  }
  if (by_count) {
    if (config.particles < 2) {
      throw std::invalid_argument("--particles: expected N >= 2, found " +
                                  std::to_string(config.particles));
    }
    size.particles = config.particles;
    size.box = std::sqrt(static_cast<double>(config.particles) * std::numbers::pi /
                         (4.0 * config.packing));
    if (size.box < minimum_box) {
      throw std::invalid_argument("--particles: N = " + std::to_string(config.particles) +
                                  " at --packing " + number(config.packing) +
                                  " gives a box of side " + number(size.box) +
                                  " sigma; expected L >= 4 sigma");
    }
  } else {
    if (!(config.box >= minimum_box) || !std::isfinite(config.box)) {
      throw std::invalid_argument("--box: expected L >= 4 sigma, found " + number(config.box));
    }
    size.box = config.box;
    size.particles =
        std::llround(config.packing * config.box * config.box * 4.0 / std::numbers::pi);
    if (size.particles < 2) {
      throw std::invalid_argument("--box / --packing: fewer than 2 particles fit");
    }
  }
  if (size.particles > 100'000'000) {
    throw std::invalid_argument("--particles: at most 1e8 supported, found " +
                                std::to_string(size.particles));
  }
  size.packing =
      static_cast<double>(size.particles) * std::numbers::pi / (4.0 * size.box * size.box);
  if (size.packing >= close_packing) {
    throw std::invalid_argument("--box: the rounded N gives nu >= 0.9069");
  }
  (void)Restitution(parse_restitution_model(config.restitution), config.epsilon, config.beta,
                    config.v0);
  validate_forcing(config.forcing);
  if (!(config.frame_interval > 0.0) || !std::isfinite(config.frame_interval)) {
    throw std::invalid_argument("--frame-interval: expected a positive time, found " +
                                number(config.frame_interval));
  }
  const int stops =
      (config.frames != 0) + (config.duration != 0.0) + (config.collisions_per_particle != 0.0);
  if (stops > 1) {
    throw std::invalid_argument(
        "--frames / --duration / --collisions-per-particle: give at most one stop");
  }
  if (config.frames < 0) {
    throw std::invalid_argument("--frames: expected >= 1, found " + std::to_string(config.frames));
  }
  if (config.duration < 0.0 || !std::isfinite(config.duration)) {
    throw std::invalid_argument("--duration: expected a positive time, found " +
                                number(config.duration));
  }
  if (config.collisions_per_particle < 0.0 || !std::isfinite(config.collisions_per_particle)) {
    throw std::invalid_argument("--collisions-per-particle: expected a positive number, found " +
                                number(config.collisions_per_particle));
  }
  if (!(config.equilibrate >= 0.0) || !std::isfinite(config.equilibrate)) {
    throw std::invalid_argument("--equilibrate: expected collisions per particle >= 0, found " +
                                number(config.equilibrate));
  }
  if (!(config.initial_temperature > 0.0) || !std::isfinite(config.initial_temperature)) {
    throw std::invalid_argument("--initial-temperature: expected T0 > 0, found " +
                                number(config.initial_temperature));
  }
  (void)collision_log_stride(config, size, config.initial_temperature);  // checks the mode
  return size;
}

double enskog_collisions(const SimConfig& config, const SystemSize& size, double temperature) {
  // Enskog rate per particle omega = 8 G sqrt(T) / sqrt(pi), G = nu g(sigma), Henderson's
  // g(sigma) = (1 - 7 nu / 16) / (1 - nu)^2; collisions = N omega t / 2.
  const double nu = size.packing;
  const double g = (1.0 - 7.0 * nu / 16.0) / ((1.0 - nu) * (1.0 - nu));
  const double omega = 8.0 * nu * g * std::sqrt(temperature / std::numbers::pi);
  const auto n = static_cast<double>(size.particles);
  if (config.collisions_per_particle > 0.0) return config.collisions_per_particle * n / 2.0;
  const double frames = config.duration > 0.0
                            ? config.duration / config.frame_interval
                            : static_cast<double>(config.frames > 0 ? config.frames : 100);
  return 0.5 * n * omega * frames * config.frame_interval;
}

std::int64_t collision_log_stride(const SimConfig& config, const SystemSize& size,
                                  double temperature) {
  const std::string& mode = config.collision_log;
  if (mode == "none") return 0;
  if (mode == "all") return 1;
  if (mode == "auto") {
    const double expected = enskog_collisions(config, size, temperature);
    return std::max<std::int64_t>(1, static_cast<std::int64_t>(std::ceil(expected / 1e6)));
  }
  std::size_t used = 0;
  long long k = 0;
  try {
    k = std::stoll(mode, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used != mode.size() || k < 1) {
    throw std::invalid_argument(
        "--collision-log: expected auto, none, all or a positive integer k, found '" + mode + "'");
  }
  return k;
}

RunSummary run_simulation(const SimConfig& config, const RunControl& control) {
  // --target-temperature: calibrate the white-noise kick for this system first.
  const SystemSize size = validate(config);
  driver::refuse_link_output(config);  // before the lock, which would follow the link
  const formats::OutputLock lock = lock_output(
      config.output, "-o " + config.output.string(),
      config.overwrite ? "--overwrite does not replace a file being written: wait for that run "
                         "to finish or stop it, or give another -o"
                       : "wait for that run to finish or stop it, or give another -o",
      control);
  prepare_fresh_run(config, control);
  SimConfig resolved = config;
  resolved.forcing =
      resolve_white_noise_kick(config.forcing, static_cast<std::size_t>(size.particles), size.box,
                               Restitution(parse_restitution_model(config.restitution),
                                           config.epsilon, config.beta, config.v0),
                               config.seed, control.message, control.interrupt);
  const std::unique_ptr<Forcing> forcing = make_forcing(resolved.forcing);
  const driver::RunPlan plan = make_plan(resolved, *forcing);
  const RunSummary summary = dispatch(
      plan, [&](const driver::RunPlan& p) { return driver::run_fresh<Ballistic>(p, control); },
      [&](const driver::RunPlan& p) { return driver::run_fresh_accelerated(p, control); });
  report_temperature(summary, config.output, control);
  return summary;
}

RunSummary resume_simulation(const std::filesystem::path& path, const SimConfig& config,
                             const RunControl& control) {
  const formats::OutputLock lock = lock_output(
      path, "--resume " + path.string(),
      "a resume continues the file once that run has finished or been stopped", control);
  SimConfig c = config;
  if (c.output.empty()) c.output = path;
  std::int64_t stored_stride = -1;
  {
    // What the fresh run stored, in one read; closed before the writer reopens the file.
    const formats::TrajectoryReader reader(path);
    if (c.forcing.model == "white-noise" && c.forcing.kick == 0.0) {
      // --target-temperature: the kick calibrated by the fresh run is in /parameters.
      const auto kick = reader.parameter(std::string(formats::parameter_keys::forcing_kick));
      if (!kick || !std::holds_alternative<double>(*kick)) {
        throw formats::FormatError(
            path.string(), "/parameters/forcing/kick",
            "expected the calibrated white-noise kick (float64), found none");
      }
      c.forcing.kick = std::get<double>(*kick);
      c.forcing.calibrated_temperature = c.forcing.target_temperature;
      c.forcing.target_temperature = 0.0;
    }
    const auto stored = reader.parameter(std::string(formats::parameter_keys::collision_log_every));
    if (stored && std::holds_alternative<std::int64_t>(*stored)) {
      stored_stride = std::get<std::int64_t>(*stored);
    }
  }
  const std::unique_ptr<Forcing> forcing = make_forcing(c.forcing);
  driver::RunPlan plan = make_plan(c, *forcing);
  plan.resume_path = path;
  // The stride actually used is the stored one (auto depends on the stop, which may change).
  if (stored_stride >= 0) plan.log_stride = stored_stride;
  const RunSummary summary = dispatch(
      plan, [&](const driver::RunPlan& p) { return driver::run_resumed<Ballistic>(p, control); },
      [&](const driver::RunPlan& p) { return driver::run_resumed_accelerated(p, control); });
  report_temperature(summary, c.output, control);
  return summary;
}

}  // namespace gran::sim
