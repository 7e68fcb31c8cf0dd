// gran-sim runs with each heat bath, through the library entry points the app calls: the
// bath's parameters land in /parameters, the same seed gives identical files, and a run cut
// short and resumed from its checkpoint reproduces the uninterrupted run bit for bit.

#include <gtest/gtest.h>

#include <cmath>
#include <optional>
#include <ostream>
#include <string>
#include <variant>
#include <vector>

#include "gran/formats/observables.hpp"
#include "gran/formats/parameter_keys.hpp"
#include "gran/formats/trajectory_reader.hpp"
#include "gran/sim/simulation.hpp"
#include "sim_test_support.hpp"

namespace gran::sim {
/// Readable test parameters in ctest names.
inline void PrintTo(const ForcingConfig& config, std::ostream* out) {
  *out << config.model << (config.remove_drift ? " (drift removed)" : "");
  if (config.redraw_probability != 1.0)
    *out << " (redraw probability " << config.redraw_probability << ")";
}
}  // namespace gran::sim

namespace {

using namespace gran::sim;
namespace keys = gran::formats::parameter_keys;
using gran::formats::TrajectoryReader;

SimConfig small_run(const ForcingConfig& forcing, const std::filesystem::path& output) {
  SimConfig c;
  c.particles = 300;
  c.packing = 0.5;
  c.restitution = "paper";
  c.forcing = forcing;
  c.frames = 8;
  c.frame_interval = 0.5;
  c.equilibrate = 20;
  c.seed = 11;
  c.initial_temperature = 1.0;
  c.output = output;
  c.collision_log = "none";
  c.check_overlaps = true;
  return c;
}

/// Every frame (positions, velocities, images) and every observable identical.
void expect_identical_files(const std::filesystem::path& a, const std::filesystem::path& b) {
  const TrajectoryReader ra(a);
  const TrajectoryReader rb(b);
  ASSERT_EQ(ra.frame_count(), rb.frame_count());
  for (std::size_t k = 0; k < ra.frame_count(); ++k) {
    const auto fa = ra.read_frame(k);
    const auto fb = rb.read_frame(k);
    ASSERT_EQ(fa.time, fb.time) << "frame " << k;
    ASSERT_EQ(fa.position, fb.position) << "frame " << k;
    ASSERT_EQ(fa.velocity, fb.velocity) << "frame " << k;
    ASSERT_EQ(fa.image, fb.image) << "frame " << k;
    ASSERT_EQ(ra.checkpoint(k), rb.checkpoint(k)) << "frame " << k;
  }
  for (const auto& spec : gran::formats::observables::all) {
    EXPECT_EQ(ra.observable(std::string(spec.name)), rb.observable(std::string(spec.name)))
        << spec.name;
  }
}

/// The parameter `key` of `file` if it is stored there with type T.
template <class T>
std::optional<T> parameter_of(const std::filesystem::path& file, std::string_view key) {
  const auto value = TrajectoryReader(file).parameter(std::string(key));
  if (!value || !std::holds_alternative<T>(*value)) return std::nullopt;
  return std::get<T>(*value);
}

double parameter_double(const std::filesystem::path& file, std::string_view key) {
  return parameter_of<double>(file, key).value_or(std::nan(""));
}

class BathRuns : public ::testing::TestWithParam<ForcingConfig> {};

TEST_P(BathRuns, DeterministicAndResumableBitForBit) {
  const test::TempDir dir;
  const ForcingConfig forcing = GetParam();
  const SimConfig full = small_run(forcing, dir / "full.h5");
  const RunSummary summary = run_simulation(full);
  EXPECT_EQ(summary.frames_written, 8);
  EXPECT_GT(summary.collisions, 1000);

  run_simulation(small_run(forcing, dir / "again.h5"));
  expect_identical_files(dir / "full.h5", dir / "again.h5");

  SimConfig first_half = small_run(forcing, dir / "resumed.h5");
  first_half.frames = 4;
  run_simulation(first_half);
  SimConfig rest = small_run(forcing, dir / "resumed.h5");
  const RunSummary resumed = resume_simulation(dir / "resumed.h5", rest);
  EXPECT_EQ(resumed.frames_written, 8);
  expect_identical_files(dir / "full.h5", dir / "resumed.h5");

  // The bath's parameters are recorded, and energy flows in.
  const TrajectoryReader reader(dir / "full.h5");
  const auto model = reader.parameter(std::string(keys::forcing_model));
  ASSERT_TRUE(model.has_value());
  EXPECT_EQ(std::get<std::string>(*model), forcing.model);
  double injected = 0.0;
  for (double e : reader.observable("interval_energy_injected")) injected += e;
  EXPECT_GT(injected, 0.0);
}

ForcingConfig white_noise() {
  return {.model = "white-noise", .kick = 0.8};
}
ForcingConfig white_noise_without_drift() {
  return {.model = "white-noise", .kick = 0.8, .remove_drift = true};
}
ForcingConfig accelerated() {
  return {.model = "accelerated", .acceleration = 1.0};
}
ForcingConfig accelerated_sometimes_redrawn() {
  return {.model = "accelerated", .acceleration = 1.0, .redraw_probability = 0.5};
}
ForcingConfig boltzmann() {
  return {.model = "boltzmann", .bath_particles = 2, .bath_temperature = 1.5};
}

INSTANTIATE_TEST_SUITE_P(EveryBath, BathRuns,
                         ::testing::Values(white_noise(), white_noise_without_drift(),
                                           accelerated(), accelerated_sometimes_redrawn(),
                                           boltzmann()),
                         [](const auto& param_info) {
                           const ForcingConfig& f = param_info.param;
                           std::string name = f.model + (f.remove_drift ? "_no_drift" : "") +
                                              (f.redraw_probability != 1.0 ? "_p_half" : "");
                           for (char& c : name) {
                             if (c == '-') c = '_';
                           }
                           return name;
                         });

TEST(BathRunParameters, EachBathRecordsItsOptions) {
  const test::TempDir dir;
  run_simulation(small_run(white_noise_without_drift(), dir / "w.h5"));
  EXPECT_EQ(parameter_double(dir / "w.h5", keys::forcing_kick), 0.8);
  EXPECT_EQ(parameter_of<std::int64_t>(dir / "w.h5", keys::forcing_remove_drift), 1);
  run_simulation(small_run(accelerated(), dir / "a.h5"));
  EXPECT_EQ(parameter_double(dir / "a.h5", keys::forcing_acceleration), 1.0);
  EXPECT_EQ(parameter_double(dir / "a.h5", keys::forcing_redraw_probability), 1.0);
  run_simulation(small_run(accelerated_sometimes_redrawn(), dir / "a2.h5"));
  EXPECT_EQ(parameter_double(dir / "a2.h5", keys::forcing_redraw_probability), 0.5);
  run_simulation(small_run(boltzmann(), dir / "b.h5"));
  EXPECT_EQ(parameter_double(dir / "b.h5", keys::forcing_bath_temperature), 1.5);
  EXPECT_EQ(parameter_of<std::int64_t>(dir / "b.h5", keys::forcing_bath_particles), 2);
}

TEST(BathRunParameters, TargetTemperatureRecordsTheCalibratedKickAndResumes) {
  // --target-temperature 1.05: the calibration runs choose dv (messages report each run), the
  // file records both, and a resume uses the recorded dv (no recalibration, same bits).
  const test::TempDir dir;
  ForcingConfig forcing;
  forcing.model = "white-noise";
  forcing.target_temperature = 1.05;
  std::vector<std::string> messages;
  RunControl control;
  control.message = [&messages](const std::string& line) { messages.push_back(line); };
  run_simulation(small_run(forcing, dir / "full.h5"), control);
  const double kick = parameter_double(dir / "full.h5", keys::forcing_kick);
  EXPECT_NEAR(kick, 0.65, 0.05);  // measured 0.654 at N = 400 (test_forcing_engine)
  EXPECT_EQ(parameter_double(dir / "full.h5", keys::forcing_target_temperature), 1.05);
  ASSERT_FALSE(messages.empty());
  EXPECT_NE(messages.front().find("calibration run 1"), std::string::npos) << messages.front();

  SimConfig first_half = small_run(forcing, dir / "resumed.h5");
  first_half.frames = 4;
  run_simulation(first_half);
  messages.clear();
  resume_simulation(dir / "resumed.h5", small_run(forcing, dir / "resumed.h5"), control);
  for (const auto& line : messages) EXPECT_EQ(line.find("calibration"), std::string::npos);
  expect_identical_files(dir / "full.h5", dir / "resumed.h5");
}

TEST(BathRunParameters, SteadyTemperatureIsReported) {
  const test::TempDir dir;
  SimConfig c = small_run(white_noise(), dir / "long.h5");
  c.frames = 41;
  std::vector<std::string> messages;
  RunControl control;
  control.message = [&messages](const std::string& line) { messages.push_back(line); };
  run_simulation(c, control);
  ASSERT_EQ(messages.size(), 1u);
  EXPECT_NE(messages[0].find("temperature steady from frame"), std::string::npos) << messages[0];
}

}  // namespace
