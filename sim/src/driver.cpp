// The parts of the frame loop (driver.hpp) that do not depend on the motion policy.

#include "driver.hpp"

#include <cmath>
#include <ctime>
#include <stdexcept>

#include "gran/formats/error.hpp"
#include "gran/formats/parameter_keys.hpp"
#include "gran/formats/resume_records.hpp"
#include "gran/formats/trajectory_reader.hpp"
#include "gran/sim/initial_state.hpp"
#include "gran/sim/resume.hpp"

namespace gran::sim::driver {

namespace {

std::string g(double x) {
  char text[32];
  std::snprintf(text, sizeof text, "%.6g", x);
  return text;
}

/// The stop as the user gives it: "--frames 50", "--duration 49 (50 frames)", ...
std::string stop_text(std::int64_t frames_total, double duration, double collisions_per_particle) {
  if (frames_total == 0) return "--collisions-per-particle " + g(collisions_per_particle);
  if (duration > 0.0) {
    return "--duration " + g(duration) + " (" + std::to_string(frames_total) + " frames)";
  }
  return "--frames " + std::to_string(frames_total);
}

std::string stop_text(const RunPlan& plan) {
  return stop_text(plan.frames_total, plan.config.duration, plan.config.collisions_per_particle);
}

}  // namespace

RunPlan make_plan(const SimConfig& config, const SystemSize& size, Forcing& forcing) {
  RunPlan plan;
  plan.config = config;
  plan.size = size;
  plan.log_stride = collision_log_stride(config, plan.size, config.initial_temperature);
  plan.forcing = &forcing;
  if (config.collisions_per_particle > 0.0) {
    plan.frames_total = 0;
  } else if (config.duration > 0.0) {
    plan.frames_total =
        static_cast<std::int64_t>(std::floor(config.duration / config.frame_interval + 1e-9)) + 1;
  } else {
    plan.frames_total = config.frames > 0 ? config.frames : 100;
  }
  return plan;
}

std::vector<formats::ObservableDeclaration> observable_declarations() {
  std::vector<formats::ObservableDeclaration> out;
  for (const auto& spec : formats::observables::all) {
    out.push_back({std::string(spec.name), std::string(spec.unit), std::string(spec.meaning)});
  }
  return out;
}

formats::Parameters run_parameters(const RunPlan& plan, const Forcing& forcing) {
  namespace key = formats::parameter_keys;
  const SimConfig& c = plan.config;
  formats::Parameters p = forcing.parameters();
  auto put = [&](std::string_view k, formats::ParameterValue v) {
    p[std::string(k)] = std::move(v);
  };
  put(key::particles, plan.size.particles);
  put(key::box, plan.size.box);
  put(key::packing_fraction, plan.size.packing);
  put(key::diameter, 1.0);
  put(key::mass, 1.0);
  put(key::restitution_model, c.restitution);
  put(key::restitution_epsilon, c.epsilon);
  put(key::restitution_beta, c.beta);
  put(key::restitution_v0, c.v0);
  put(key::forcing_model, forcing.name());
  put(key::initial_temperature, c.initial_temperature);
  put(key::equilibrate, c.equilibrate);
  put(key::frame_interval, c.frame_interval);
  put(key::seed, static_cast<std::int64_t>(c.seed));
  put(key::collision_log_every, plan.log_stride);
  put(key::software_version, std::string(formats::software_version));
  put(key::software_git_commit, std::string(formats::git_commit));
  put(key::command_line, c.command_line);
  put(key::config, c.config_text);
  // Stop criterion (extra keys of the free-form tree).
  put(stop_frames_key, plan.frames_total);
  put(stop_collisions_key, c.collisions_per_particle);
  return p;
}

CheckpointShape checkpoint_shape(const RunPlan& plan, bool accelerated) {
  return {plan.forcing->state_words(),
          accelerated ? static_cast<std::size_t>(plan.size.particles) : std::size_t{0}};
}

void refuse_link_output(const SimConfig& config) {
  std::error_code ec;
  if (std::filesystem::is_symlink(std::filesystem::symlink_status(config.output, ec))) {
    // The file is built under a temporary name and renamed into place (TrajectoryWriter), which
    // would replace the link by a regular file and leave its target as it was.
    const std::filesystem::path target = std::filesystem::read_symlink(config.output, ec);
    const std::filesystem::path resolved =
        (target.is_absolute() ? target : config.output.parent_path() / target).lexically_normal();
    const bool dangling = !std::filesystem::exists(config.output, ec);
    throw std::invalid_argument(
        "-o " + config.output.string() + ": is a symbolic link to " + target.string() +
        (dangling ? ", which does not exist" : "") +
        "; gran-sim writes its output under a temporary name and renames it into place, which "
        "would replace the link rather than write to its target: give -o " +
        resolved.string() + " to write there" +
        (dangling ? "" : " (with --overwrite to replace it)") + ", or remove the link");
  }
}

void check_new_output(const SimConfig& config) {
  refuse_link_output(config);
  std::error_code ec;
  if (!config.overwrite && std::filesystem::exists(config.output, ec)) {
    throw std::invalid_argument("-o " + config.output.string() +
                                ": the file exists; give --overwrite to replace it, --resume " +
                                config.output.string() +
                                " to continue the run in it, or "
                                "another -o");
  }
}

StartState lattice_start(const RunPlan& plan) {
  Rng initial(plan.config.seed, RngStream::initial_state);
  InitialState state = make_lattice_state(static_cast<std::size_t>(plan.size.particles),
                                          plan.size.box, plan.config.initial_temperature, initial);
  StartState start;
  start.position = std::move(state.position);
  start.velocity = std::move(state.velocity);
  start.checkpoint.forcing_rng = Rng(plan.config.seed, RngStream::forcing).state();
  start.collision_log_every = 0;  // nothing is logged while equilibrating
  return start;
}

EngineSetup engine_setup(const RunPlan& plan, StartState start) {
  const SimConfig& c = plan.config;
  EngineSetup setup;
  setup.box = plan.size.box;
  setup.restitution = Restitution(parse_restitution_model(c.restitution), c.epsilon, c.beta, c.v0);
  setup.position = std::move(start.position);
  setup.velocity = std::move(start.velocity);
  setup.image = std::move(start.image);
  setup.acceleration = std::move(start.checkpoint.acceleration);
  setup.forcing_rng = start.checkpoint.forcing_rng;
  setup.collision_log_every = start.collision_log_every;
  setup.collision_log_phase = start.checkpoint.collision_log_phase;
  setup.check_overlaps = c.check_overlaps;
  return setup;
}

ResumePoint read_resume_point(const RunPlan& plan, bool accelerated, const RunControl& control) {
  const std::filesystem::path& path = *plan.resume_path;
  const std::string file = path.string();
  const auto n = static_cast<std::size_t>(plan.size.particles);
  const formats::TrajectoryReader reader(path);
  ResumePoint point;
  point.frames = reader.frame_count();
  point.resumes = formats::resume_count(reader.parameters());
  if (point.frames == 0) {
    throw formats::FormatError(file, "/particles", "expected at least one frame, found 0");
  }
  if (reader.info().particle_count != n) {
    throw formats::FormatError(file, "/particles",
                               "expected " + std::to_string(n) +
                                   " particles (from its stored config), found " +
                                   std::to_string(reader.info().particle_count));
  }
  const std::size_t last = point.frames - 1;
  // The stored frames a resume continues must pass the reader's checks (finite positions inside
  // the box, checksums), not only the last one it starts from.
  for (std::size_t k = 0; k < last; ++k) (void)reader.read_frame(k);
  formats::Frame frame = reader.read_frame(last);
  const CheckpointShape shape = checkpoint_shape(plan, accelerated);
  point.start.checkpoint = Checkpoint::decode(reader.checkpoint(last), shape, file, last);
  if (frame.velocity.size() != n || frame.image.size() != n) {
    throw formats::FormatError(file, "/particles", "expected velocities and images to resume from");
  }
  point.start.position = std::move(frame.position);
  point.start.velocity = std::move(frame.velocity);
  point.start.image = std::move(frame.image);
  point.start.collision_log_every = plan.log_stride;

  const auto frames = static_cast<std::int64_t>(point.frames);
  const std::string stop = stop_text(plan);
  if (at_stop(plan, frames, point.start.checkpoint.collisions)) {
    // Past the stop if the run would have ended before the file's last frame.
    if (frames >= 2 &&
        at_stop(
            plan, frames - 1,
            Checkpoint::decode(reader.checkpoint(last - 1), shape, file, last - 1).collisions)) {
      throw std::invalid_argument(stop + ": " + file + " already holds " + std::to_string(frames) +
                                  " frames, more than this stop gives, and a resume only "
                                  "appends; give more than " +
                                  std::to_string(frames) +
                                  " frames (or a later --duration / --collisions-per-particle) "
                                  "to extend the run");
    }
    point.nothing_to_do = "nothing to do: " + file + " already holds the " +
                          std::to_string(frames) + " frames of " + stop +
                          "; give a larger --frames, --duration or --collisions-per-particle "
                          "to extend the run";
    return point;
  }
  if (control.message) {
    const StoredStop before = latest_stop(reader.parameters(), file);
    const bool extends = before.frames != plan.frames_total ||
                         (plan.frames_total == 0 &&
                          before.collisions_per_particle != plan.config.collisions_per_particle);
    const double t = static_cast<double>(last) * plan.config.frame_interval;
    std::string what = "resuming " + file + " after frame " + std::to_string(last) +
                       " (t = " + g(t) + " sigma/v0) up to " + stop;
    if (plan.frames_total > 0) {
      what += ": " + std::to_string(plan.frames_total - frames) + " more frames, to t = " +
              g(static_cast<double>(plan.frames_total - 1) * plan.config.frame_interval) +
              " sigma/v0";
    }
    if (extends) {
      what += "; this extends the run, whose stop was " +
              stop_text(before.frames, 0.0, before.collisions_per_particle);
    }
    control.message(what);
  }
  return point;
}

formats::Parameters resume_record(const RunPlan& plan, std::size_t resumes,
                                  std::size_t first_frame) {
  const std::string k = formats::resume_prefix(resumes + 1);
  char date[32];
  const std::time_t now = std::time(nullptr);
  std::tm utc{};
  gmtime_r(&now, &utc);
  std::strftime(date, sizeof date, "%Y-%m-%dT%H:%M:%SZ", &utc);
  return {
      {k + "first_frame", static_cast<std::int64_t>(first_frame)},
      {k + "software", std::string(formats::software_version) + " (" + formats::git_commit + ")"},
      {k + "command_line", plan.config.command_line},
      {k + "date", std::string(date)},
      {k + std::string(stop_frames_key), plan.frames_total},
      {k + std::string(stop_collisions_key), plan.config.collisions_per_particle}};
}

std::string collapse_message(const RunPlan& plan, const std::string& where, double time,
                             std::int64_t events, double span) {
  const SimConfig& c = plan.config;
  std::string restitution = "--restitution " + c.restitution;
  if (c.restitution == "constant") {
    restitution += " --epsilon " + g(c.epsilon);
  } else if (c.restitution == "paper") {
    restitution += " --epsilon " + g(c.epsilon) + " --beta " + g(c.beta) + " --v0 " + g(c.v0);
  }
  return "inelastic collapse " + where + g(time) + " sigma/v0: " + std::to_string(events) +
         " events while the clock advanced by less than " + g(span) + " sigma/v0 (" + restitution +
         "); the velocity-dependent e(u) of the paper (--restitution paper) removes collapse";
}

}  // namespace gran::sim::driver
