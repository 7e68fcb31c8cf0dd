#include "gran/sim/run_estimate.hpp"

#include <chrono>
#include <cmath>
#include <memory>
#include <string>
#include <utility>

#include "accelerated_driver.hpp"
#include "driver.hpp"
#include "gran/formats/trajectory_size.hpp"
#include "gran/sim/kick_calibration.hpp"
#include "gran/sim/motion.hpp"
#include "gran/sim/white_noise_calibration.hpp"

namespace gran::sim {

namespace {

/// --target-temperature without --kick: the trial drives with the mean-field kick, as the
/// calibration's first run does, and sizes the log for the target.
ForcingConfig trial_forcing(const SimConfig& config, const Restitution& e) {
  ForcingConfig forcing = config.forcing;
  if (forcing.model == "white-noise" && forcing.kick == 0.0 && forcing.target_temperature > 0.0) {
    forcing.kick = mean_field_kick(forcing.target_temperature, [&e](double u) { return e(u); });
    forcing.calibrated_temperature = forcing.target_temperature;
    forcing.target_temperature = 0.0;
  }
  return forcing;
}

/// The file of `plan` with collision-log stride `stride`: its header's layout and the trial's
/// last state as the sample frame.
RunEstimate::File file_estimate(const driver::RunPlan& plan, const std::string& setting,
                                std::int64_t stride, const formats::Frame& sample,
                                std::int64_t frames, double collisions) {
  formats::TrajectoryHeader header;
  header.particle_count = static_cast<std::size_t>(plan.size.particles);
  header.observables = driver::observable_declarations();
  header.collision_log = stride > 0;
  header.checkpoint_words =
      driver::checkpoint_shape(plan, plan.forcing->uses_acceleration()).words();
  RunEstimate::File file;
  file.collision_log = setting;
  file.stride = stride;
  file.collision_rows = stride > 0 ? std::ceil(collisions / static_cast<double>(stride)) : 0.0;
  file.bytes = formats::trajectory_size(header, sample).file_bytes(frames, file.collision_rows);
  return file;
}

}  // namespace

RunEstimate estimate_run(const SimConfig& config, double trial_seconds) {
  RunEstimate estimate;
  estimate.size = validate_parameters(config);
  const Restitution e(parse_restitution_model(config.restitution), config.epsilon, config.beta,
                      config.v0);
  SimConfig trial_config = config;
  trial_config.forcing = trial_forcing(config, e);
  const bool calibrates = trial_config.forcing.calibrated_temperature > 0.0 &&
                          config.forcing.calibrated_temperature == 0.0;
  const std::unique_ptr<Forcing> forcing = make_forcing(trial_config.forcing);
  driver::RunPlan plan = driver::make_plan(trial_config, estimate.size, *forcing);
  const auto n = static_cast<double>(estimate.size.particles);
  estimate.equilibration_collisions =
      static_cast<std::int64_t>(std::llround(config.equilibrate * n / 2.0));

  const double target = trial_config.forcing.calibrated_temperature;
  const driver::TrialMeasurement trial = forcing->uses_acceleration()
                                             ? driver::timed_trial_accelerated(plan, trial_seconds)
                                             : driver::timed_trial<Ballistic>(plan, trial_seconds);
  estimate.trial_seconds = trial.wall_seconds;
  estimate.trial_collisions = trial.collisions;
  estimate.trial_is_whole_run = trial.whole_run;
  estimate.temperature = trial.temperature;
  estimate.collision_rate = trial.late_time > 0.0 ? trial.late_collisions / trial.late_time : NAN;
  if (calibrates && trial.temperature > 0.0) {
    // The calibrated run is at the target; the rate goes as sqrt(T) (Enskog).
    estimate.collision_rate *= std::sqrt(target / trial.temperature);
  }

  // Collisions since frame 0, and the frames of a stop by collisions per particle.
  const double dt = config.frame_interval;
  if (trial.whole_run) {
    estimate.frames = trial.frames + 1;
    estimate.collisions = static_cast<double>(trial.collisions - trial.equilibration_collisions);
  } else if (plan.frames_total > 0) {
    estimate.frames = plan.frames_total;
    estimate.collisions = estimate.collision_rate * static_cast<double>(plan.frames_total - 1) * dt;
  } else {
    const double wanted = config.collisions_per_particle * n / 2.0;
    const double per_frame = estimate.collision_rate * dt;
    estimate.frames = static_cast<std::int64_t>(std::ceil(wanted / per_frame)) + 1;
    estimate.collisions = per_frame * static_cast<double>(estimate.frames - 1);
  }

  // Wall time: the trial's cost per collision before and after frame 0, and per frame the
  // cost of compressing one frame (most of what writing it costs).
  const auto per = [](double seconds, std::int64_t collisions) {
    return collisions > 0 ? seconds / static_cast<double>(collisions) : NAN;
  };
  const double equilibration_cost =
      per(trial.equilibration_wall_seconds, trial.equilibration_collisions);
  const std::int64_t recorded = trial.collisions - trial.equilibration_collisions;
  const double recorded_cost =
      recorded > 0 ? per(trial.wall_seconds - trial.equilibration_wall_seconds, recorded)
                   : equilibration_cost;
  const auto compress_start = std::chrono::steady_clock::now();
  const RunEstimate::File requested =
      file_estimate(plan, config.collision_log, plan.log_stride, trial.frame, estimate.frames,
                    estimate.collisions);
  const double frame_cost =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - compress_start).count();
  estimate.wall_seconds =
      static_cast<double>(estimate.equilibration_collisions) *
          (std::isfinite(equilibration_cost) ? equilibration_cost : recorded_cost) +
      estimate.collisions * recorded_cost + static_cast<double>(estimate.frames) * frame_cost;

  if (calibrates) {
    const WhiteNoiseCalibrationConfig calibration;
    estimate.calibration_runs = calibration.max_runs;
    estimate.calibration_run_collisions =
        static_cast<double>(calibration.equilibrate + calibration.measure) * n / 2.0;
    estimate.calibration_run_seconds =
        estimate.calibration_run_collisions *
        (std::isfinite(equilibration_cost) ? equilibration_cost : recorded_cost);
  }

  // The file under each --collision-log setting; "auto" sized as the run sizes it, for the
  // target or the trial's temperature.
  SimConfig automatic = trial_config;
  automatic.collision_log = "auto";
  const std::int64_t auto_stride =
      collision_log_stride(automatic, estimate.size, target > 0.0 ? target : trial.temperature);
  for (const auto& [setting, stride] :
       {std::pair<std::string, std::int64_t>{"none", 0}, {"all", 1}, {"auto", auto_stride}}) {
    estimate.files.push_back(
        file_estimate(plan, setting, stride, trial.frame, estimate.frames, estimate.collisions));
    if (setting == config.collision_log) estimate.requested = estimate.files.size() - 1;
  }
  if (config.collision_log != "none" && config.collision_log != "all" &&
      config.collision_log != "auto") {
    estimate.files.push_back(requested);
    estimate.requested = estimate.files.size() - 1;
  }
  return estimate;
}

}  // namespace gran::sim
