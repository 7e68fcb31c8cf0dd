#pragma once
// The frame loop of gran-sim for one motion policy: the part of run_simulation /
// resume_simulation after validation. A template so the accelerated bath can instantiate it
// for Engine<Accelerated> from its own .cpp (with engine_impl.hpp).

#include <algorithm>
#include <chrono>
#include <cmath>
#include <optional>
#include <string>
#include <vector>

#include "gran/formats/observables.hpp"
#include "gran/formats/trajectory_writer.hpp"
#include "gran/formats/version.hpp"
#include "gran/sim/checkpoint.hpp"
#include "gran/sim/engine.hpp"
#include "gran/sim/simulation.hpp"

namespace gran::sim::driver {

/// Everything the frame loop needs that does not depend on the motion policy.
struct RunPlan {
  SimConfig config;
  SystemSize size;
  std::int64_t log_stride = 0;
  std::int64_t frames_total = 0;  ///< 0: stop by collisions per particle
  Forcing* forcing = nullptr;
  // Resume only:
  std::optional<std::filesystem::path> resume_path;
};

/// The plan of `config` (of system `size`, see validate): its stop in frames (0: by collisions)
/// and its collision-log stride at T0.
RunPlan make_plan(const SimConfig& config, const SystemSize& size, Forcing& forcing);

formats::Parameters run_parameters(const RunPlan& plan, const Forcing& forcing);
std::vector<formats::ObservableDeclaration> observable_declarations();

/// The checkpoint sizes of this run under a motion policy with or without accelerations.
CheckpointShape checkpoint_shape(const RunPlan& plan, bool accelerated);

/// What a run starts from: the lattice of a fresh run, or the last frame and checkpoint of a
/// resumed one.
struct StartState {
  std::vector<Eigen::Vector2d> position;
  std::vector<Eigen::Vector2d> velocity;
  std::vector<Eigen::Vector2i> image;  ///< empty: all zero
  Checkpoint checkpoint;
  std::int64_t collision_log_every = 0;  ///< 0 while a fresh run equilibrates
};

/// The lattice at T0 and the seeded forcing stream of a fresh run.
StartState lattice_start(const RunPlan& plan);

/// The engine setup of every run, fresh or resumed.
EngineSetup engine_setup(const RunPlan& plan, StartState start);

/// Where a resume continues: the file's last frame, or why there is nothing to do.
struct ResumePoint {
  std::size_t frames = 0;   ///< frames in the file
  std::size_t resumes = 0;  ///< continuations recorded before this one
  StartState start;
  std::string nothing_to_do;  ///< non-empty: the file already ends at the stop (why)
};

/// Reads the resume point of plan.resume_path and tells control.message what the resume
/// does. Throws formats::FormatError for a file that does not fit the stored run, and
/// std::invalid_argument naming the stop option for a stop the file is already past.
ResumePoint read_resume_point(const RunPlan& plan, bool accelerated, const RunControl& control);

/// Refuses (std::invalid_argument naming -o and the link's target) a symbolic link as the
/// output, dangling or not.
void refuse_link_output(const SimConfig& config);

/// Refuses (std::invalid_argument naming -o) an existing output without --overwrite, and a
/// symbolic link as the output (refuse_link_output).
void check_new_output(const SimConfig& config);

/// Temperature per degree of freedom of the engine's synchronised velocities, V_cm subtracted.
template <class Motion>
double temperature_of(const Engine<Motion>& engine) {
  const std::size_t n = engine.size();
  Eigen::Vector2d mean = Eigen::Vector2d::Zero();
  for (std::size_t i = 0; i < n; ++i) mean += engine.velocity_of(i);
  mean /= static_cast<double>(n);
  double sum = 0.0;
  for (std::size_t i = 0; i < n; ++i) sum += (engine.velocity_of(i) - mean).squaredNorm();
  return sum / (2.0 * static_cast<double>(n));
}

template <class Motion>
std::vector<double> frame_observables(const Engine<Motion>& engine) {
  const std::size_t n = engine.size();
  double kinetic = 0.0;
  Eigen::Vector2d momentum = Eigen::Vector2d::Zero();
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Vector2d v = engine.velocity_of(i);
    kinetic += 0.5 * v.squaredNorm();
    momentum += v;
  }
  const Eigen::Vector2d mean = momentum / static_cast<double>(n);
  const IntervalTally& t = engine.tally();
  // Order: formats::observables::all.
  return {kinetic,
          temperature_of(engine),
          mean.x(),
          mean.y(),
          t.duration,
          static_cast<double>(t.collisions),
          t.sum_approach_speed,
          t.sum_restitution_speed,
          t.sum_virial,
          t.sum_relative_speed_squared,
          t.thermal_energy_integral,
          t.energy_dissipated,
          t.energy_injected};
}

template <class Motion>
Checkpoint checkpoint_of(const Engine<Motion>& engine, const Forcing& forcing,
                         std::int64_t collisions) {
  Checkpoint c;
  c.collisions = collisions;
  c.collision_log_phase = engine.collision_log_phase();
  c.forcing_rng = engine.forcing_rng().state();
  c.forcing_state.resize(forcing.state_words());
  forcing.save_state(c.forcing_state);
  if constexpr (Motion::accelerated) {
    c.acceleration.reserve(engine.size());
    for (std::size_t i = 0; i < engine.size(); ++i)
      c.acceleration.push_back(engine.acceleration_of(i));
  }
  return c;
}

/// Thrown out of the engine's progress callback to abandon the frame in progress.
struct FrameAbandoned {
  int signal = 0;        ///< the interrupting signal, or 0
  std::string collapse;  ///< non-empty: the inelastic-collapse message
};

std::string collapse_message(const RunPlan& plan, const std::string& where, double time,
                             std::int64_t events, double span);

/// The in-frame checks, called from the engine's progress callback (every 2^18 events, see
/// Engine::set_progress): a signal, and inelastic collapse (infinitely many collisions in
/// finite time, e.g. a constant e well below 1 without forcing), which shows as a clock that
/// stops advancing - with collisions piling up at one instant, or with rounding-level grazing
/// contacts re-predicted forever. Criterion: more than min(4000 N, 4e8) events while the local
/// clock advances by less than 1e-9 of the frame interval since the last point at which it had
/// advanced by at least that much. A healthy gas needs ~2 K / (N w) for K collisions (w the
/// per-particle collision rate) and has at most a few tens of events (crossings, stale
/// predictions) per collision even when dilute: 4000 N events cover at least ~50 mean free
/// times (4e8 events at N = 1e7 still ~1), so the criterion could fire only for a frame
/// interval above ~1e9 mean free times, far beyond any real run; a collapse trips it within
/// about a second.
class CollapseWatch {
 public:
  static constexpr std::int64_t callback_events = std::int64_t{1} << 18;

  /// `where` precedes the time in the message (for time since the start of equilibration).
  explicit CollapseWatch(const RunPlan& plan, std::string where = "at t = ")
      : plan_(&plan),
        where_(std::move(where)),
        span_(1e-9 * plan.config.frame_interval),
        limit_events_(std::min<std::int64_t>(4000 * plan.size.particles, 400'000'000)) {}

  void restart() {
    anchor_time_ = 0.0;
    calls_ = 0;
  }

  /// Throws FrameAbandoned on a signal or a collapse; `offset` + `t` is the run's time.
  void check(const RunControl& control, double offset, double t) {
    if (control.interrupt != nullptr && *control.interrupt != 0) {
      throw FrameAbandoned{static_cast<int>(*control.interrupt), {}};
    }
    ++calls_;
    if (t - anchor_time_ >= span_) {
      anchor_time_ = t;
      calls_ = 0;
    } else if (calls_ * callback_events > limit_events_) {
      throw FrameAbandoned{
          0, collapse_message(*plan_, where_, offset + t, calls_ * callback_events, span_)};
    }
  }

 private:
  const RunPlan* plan_;
  std::string where_;
  double span_;
  std::int64_t limit_events_;
  double anchor_time_ = 0.0;
  std::int64_t calls_ = 0;
};

/// Whether a run holding `frames` frames and `collisions` collisions since frame 0 has reached
/// its stop: the frame count, or else the collisions per particle (2 C / N).
inline bool at_stop(const RunPlan& plan, std::int64_t frames, std::int64_t collisions) {
  if (plan.frames_total > 0) return frames >= plan.frames_total;
  return 2.0 * static_cast<double>(collisions) / static_cast<double>(plan.size.particles) >=
         plan.config.collisions_per_particle;
}

/// Runs the frame loop; `setup` is the fresh or restored state, `first_frame` the index of the
/// next frame to write (0 for a fresh run), `writer` already open.
template <class Motion>
RunSummary run_frames(Engine<Motion>& engine, formats::TrajectoryWriter& writer,
                      const RunPlan& plan, std::int64_t first_frame, std::int64_t collisions,
                      const RunControl& control) {
  using Clock = std::chrono::steady_clock;
  const auto start = Clock::now();
  auto last_report = start;
  const double dt = plan.config.frame_interval;
  const auto n = static_cast<double>(plan.size.particles);
  const std::int64_t collisions_at_start = collisions;
  RunSummary summary;
  formats::Frame frame;
  // Within a frame about once a second; `written` (a frame was just written) always.
  auto report = [&](std::int64_t frame_index, double local_time, std::int64_t in_frame,
                    bool written) {
    if (!control.progress) return;
    const auto now = Clock::now();
    if (!written && now - last_report < std::chrono::seconds(1)) return;
    last_report = now;
    Progress p;
    p.frame = frame_index;
    p.frames_total = plan.frames_total;
    p.time = static_cast<double>(frame_index - 1) * dt + local_time;
    p.collisions = collisions + in_frame;
    const double wall = std::chrono::duration<double>(now - start).count();
    p.collisions_per_second = static_cast<double>(p.collisions - collisions_at_start) / wall;
    if (plan.frames_total > 0) {
      const double done = p.time - static_cast<double>(first_frame - 1) * dt;
      const double todo = static_cast<double>(plan.frames_total - 1) * dt - p.time;
      if (done > 0.0) p.eta_seconds = wall * todo / done;
    } else if (plan.config.collisions_per_particle > 0.0) {
      const double target = plan.config.collisions_per_particle * n / 2.0;
      const double done = static_cast<double>(p.collisions - collisions_at_start);
      if (done > 0.0) p.eta_seconds = wall * (target - static_cast<double>(p.collisions)) / done;
    }
    control.progress(p);
  };
  CollapseWatch watch(plan);
  bool abandoned_frame = false;
  std::int64_t k = first_frame;
  for (;; ++k) {
    if (k > 0) {
      watch.restart();
      // The interrupt flag and the collapse criterion are checked in the engine's callback,
      // so neither costs anything per event; leaving run_until by an exception abandons the
      // frame in progress (the engine is discarded, the file keeps the finished frames).
      engine.set_progress([&](std::int64_t c, double t) {
        watch.check(control, static_cast<double>(k - 1) * dt, t);
        report(k, t, c, false);
      });
      try {
        engine.run_until(dt);
      } catch (const FrameAbandoned& abandoned) {
        summary.interrupted_by = abandoned.signal;
        summary.collapse = abandoned.collapse;
        abandoned_frame = true;
        break;
      }
      collisions += engine.tally().collisions;
      auto log = engine.take_collision_log();
      const double offset = static_cast<double>(k - 1) * dt;
      for (auto& record : log) record.time += offset;
      if (!log.empty()) writer.append_collisions(log);
    }
    frame.step = k;
    frame.time = static_cast<double>(k) * dt;
    engine.fill_frame(frame);
    const std::vector<double> values = frame_observables(engine);
    writer.write_frame(frame, values, checkpoint_of(engine, *plan.forcing, collisions).encode());
    engine.reset_tally();
    if (at_stop(plan, k + 1, collisions)) break;
    report(k + 1, 0.0, 0, true);
    if (control.interrupt != nullptr && *control.interrupt != 0) {
      summary.interrupted_by = static_cast<int>(*control.interrupt);
      break;
    }
  }
  writer.close();
  // Frame k is in the file unless it was abandoned.
  summary.frames_written = abandoned_frame ? k : k + 1;
  summary.collisions = collisions;
  summary.wall_seconds = std::chrono::duration<double>(Clock::now() - start).count();
  summary.collisions_per_second =
      summary.wall_seconds > 0.0
          ? static_cast<double>(collisions - collisions_at_start) / summary.wall_seconds
          : 0.0;
  summary.engine_bytes = engine.memory_bytes();
  return summary;
}

/// Equilibrates a fresh engine for plan.config.equilibrate collisions per particle; returns
/// the summary of a run stopped by a signal or a collapse meanwhile.
template <class Motion>
std::optional<RunSummary> equilibrate(Engine<Motion>& engine, const RunPlan& plan,
                                      const RunControl& control) {
  // In chunks of 10 collisions per particle so a signal is noticed.
  const auto n = static_cast<std::int64_t>(plan.size.particles);
  const auto total = static_cast<std::int64_t>(
      std::llround(plan.config.equilibrate * static_cast<double>(n) / 2.0));
  const std::int64_t chunk = std::max<std::int64_t>(5 * n, 1);
  const auto start = std::chrono::steady_clock::now();
  CollapseWatch watch(plan, "while equilibrating at t = ");
  double elapsed = 0.0;  // equilibration time before this chunk, sigma/v0
  engine.set_progress([&](std::int64_t, double t) { watch.check(control, elapsed, t); });
  for (std::int64_t done = 0; done < total;) {
    const std::int64_t count = std::min(chunk, total - done);
    watch.restart();
    try {
      elapsed += engine.run_collisions(count);
    } catch (const FrameAbandoned& abandoned) {
      RunSummary summary;
      summary.interrupted_by = abandoned.signal;
      summary.collapse = abandoned.collapse;
      return summary;
    }
    done += count;
    if (control.interrupt != nullptr && *control.interrupt != 0) {
      RunSummary summary;
      summary.interrupted_by = static_cast<int>(*control.interrupt);
      return summary;
    }
    if (control.progress) {
      Progress p;
      p.equilibrating = true;
      p.collisions = done;
      const double wall =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      p.collisions_per_second = wall > 0.0 ? static_cast<double>(done) / wall : 0.0;
      if (done > 0)
        p.eta_seconds = wall * static_cast<double>(total - done) / static_cast<double>(done);
      control.progress(p);
    }
  }
  return std::nullopt;
}

template <class Motion>
RunSummary record_fresh(Engine<Motion>& engine, const RunPlan& plan, const RunControl& control);

/// What a timed trial of a fresh run measured (gran-sim --estimate).
struct TrialMeasurement {
  double wall_seconds = 0.0;
  std::int64_t collisions = 0;                ///< from the lattice start
  double equilibration_wall_seconds = 0.0;    ///< of its part before frame 0
  std::int64_t equilibration_collisions = 0;  ///< of its part before frame 0
  std::int64_t frames = 0;                    ///< frame intervals completed after frame 0
  bool whole_run = false;                     ///< it reached the run's stop
  double late_collisions = 0.0;  ///< collisions in the steps of its second half (wall time)
  double late_time = 0.0;        ///< their simulated time, sigma/v0
  double temperature = 0.0;      ///< at its end, m v0^2
  formats::Frame frame;          ///< its last state
};

/// Thrown out of the engine's progress callback when a trial's time is up.
struct TrialTimeUp {};

/// The beginning of the fresh run of `plan` as the run does it - the lattice, the equilibration
/// in chunks of 10 collisions per particle, then frame intervals with collisions logged every
/// plan.log_stride-th - until `budget_seconds` of wall time have passed (checked every 2^18
/// events and after every step) or the run's stop is reached. Nothing is written; temperature
/// and frame are those after the last completed step.
template <class Motion>
TrialMeasurement timed_trial(const RunPlan& plan, double budget_seconds) {
  using Clock = std::chrono::steady_clock;
  Engine<Motion> engine(engine_setup(plan, lattice_start(plan)), *plan.forcing);
  engine.start_forcing();
  const auto n = static_cast<std::int64_t>(plan.size.particles);
  const auto equilibration = static_cast<std::int64_t>(
      std::llround(plan.config.equilibrate * static_cast<double>(n) / 2.0));
  struct Step {
    double wall_end;
    std::int64_t collisions;
    double time;
  };
  std::vector<Step> steps;
  TrialMeasurement m;
  const auto start = Clock::now();
  const auto wall = [&] { return std::chrono::duration<double>(Clock::now() - start).count(); };
  // The state after the last completed step (the engine is not synchronised within one).
  const auto keep_state = [&] {
    m.temperature = temperature_of(engine);
    engine.fill_frame(m.frame);
  };
  keep_state();
  std::int64_t in_step = 0;
  double step_time = 0.0;
  engine.set_progress([&](std::int64_t c, double t) {
    in_step = c;
    step_time = t;
    if (wall() > budget_seconds) throw TrialTimeUp{};
  });
  bool time_up = false;
  try {
    while (m.collisions < equilibration && !time_up) {
      const std::int64_t count =
          std::min(std::max<std::int64_t>(5 * n, 1), equilibration - m.collisions);
      const double time = engine.run_collisions(count);
      m.collisions += count;
      steps.push_back({wall(), count, time});
      keep_state();
      time_up = wall() > budget_seconds;
    }
    m.equilibration_wall_seconds = wall();
    m.equilibration_collisions = m.collisions;
    engine.start_recording(plan.log_stride);
    engine.reset_tally();
    while (!time_up) {
      if (at_stop(plan, m.frames + 1, m.collisions - m.equilibration_collisions)) {
        m.whole_run = true;
        break;
      }
      engine.run_until(plan.config.frame_interval);
      (void)engine.take_collision_log();
      m.collisions += engine.tally().collisions;
      steps.push_back({wall(), engine.tally().collisions, plan.config.frame_interval});
      engine.reset_tally();
      ++m.frames;
      keep_state();
      time_up = wall() > budget_seconds;
    }
  } catch (const TrialTimeUp&) {
    // The step in progress counts as far as it got.
    m.collisions += in_step;
    steps.push_back({wall(), in_step, step_time});
    if (m.collisions < equilibration) {
      m.equilibration_collisions = m.collisions;
      m.equilibration_wall_seconds = wall();
    }
  }
  m.wall_seconds = wall();
  for (const Step& step : steps) {
    if (step.wall_end > 0.5 * m.wall_seconds || &step == &steps.back()) {
      m.late_collisions += static_cast<double>(step.collisions);
      m.late_time += step.time;
    }
  }
  return m;
}

/// A fresh run: lattice, forcing start, equilibration, then frames from 0.
template <class Motion>
RunSummary run_fresh(const RunPlan& plan, const RunControl& control) {
  Engine<Motion> engine(engine_setup(plan, lattice_start(plan)), *plan.forcing);
  engine.start_forcing();
  if (std::optional<RunSummary> stopped = equilibrate(engine, plan, control)) return *stopped;
  engine.reset_tally();

  // --collision-log auto is sized for the temperature of the recorded part: the target the
  // kick was calibrated for, else what equilibration reached (a driven run heats up from T0).
  RunPlan recorded = plan;
  if (plan.config.collision_log == "auto") {
    const double target = plan.config.forcing.calibrated_temperature;
    recorded.log_stride = collision_log_stride(plan.config, plan.size,
                                               target > 0.0 ? target : temperature_of(engine));
  }
  return record_fresh(engine, recorded, control);
}

/// The recorded part of a fresh run: the file and frames from 0.
template <class Motion>
RunSummary record_fresh(Engine<Motion>& engine, const RunPlan& plan, const RunControl& control) {
  // Recording starts from the equilibrated state: logging from here on, images from zero.
  engine.start_recording(plan.log_stride);

  formats::TrajectoryHeader header;
  header.particle_count = static_cast<std::size_t>(plan.size.particles);
  header.observables = observable_declarations();
  header.parameters = run_parameters(plan, *plan.forcing);
  header.creator_name = "gran-sim";
  header.creator_version =
      std::string(formats::software_version) + " (" + formats::git_commit + ")";
  header.collision_log = plan.log_stride > 0;
  header.checkpoint_words = checkpoint_shape(plan, Motion::accelerated).words();
  check_new_output(plan.config);  // again: the file may have appeared while equilibrating
  formats::TrajectoryWriter writer = formats::TrajectoryWriter::create(plan.config.output, header);
  return run_frames(engine, writer, plan, 0, 0, control);
}

/// The record of continuation number `resumes` + 1, which writes frames from `first_frame` on:
/// who continued the run, how and when (the frames before it are the fresh run's, named by
/// /h5md/creator, or the earlier continuations').
formats::Parameters resume_record(const RunPlan& plan, std::size_t resumes,
                                  std::size_t first_frame);

/// Continues the run in plan.resume_path from its last complete frame.
template <class Motion>
RunSummary run_resumed(const RunPlan& plan, const RunControl& control) {
  ResumePoint point = read_resume_point(plan, Motion::accelerated, control);
  const auto frames = static_cast<std::int64_t>(point.frames);
  const std::int64_t collisions = point.start.checkpoint.collisions;
  if (!point.nothing_to_do.empty()) {
    RunSummary summary;
    summary.frames_written = frames;
    summary.collisions = collisions;
    summary.nothing_to_do = point.nothing_to_do;
    return summary;
  }
  plan.forcing->restore_state(point.start.checkpoint.forcing_state);
  Engine<Motion> engine(engine_setup(plan, std::move(point.start)), *plan.forcing);
  formats::TrajectoryWriter writer =
      formats::TrajectoryWriter::reopen(*plan.resume_path, point.frames);
  writer.add_parameters(resume_record(plan, point.resumes, point.frames));
  return run_frames(engine, writer, plan, frames, collisions, control);
}

}  // namespace gran::sim::driver
