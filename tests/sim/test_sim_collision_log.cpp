// --collision-log auto: the stride is sized for the temperature of the recorded run (the
// calibrated --target-temperature, else the steady state equilibration reached), not for the
// initial temperature T0 a driven run heats up from. Runs the real gran-sim binary.

#include <gtest/gtest.h>

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "gran/formats/parameter_keys.hpp"
#include "gran/formats/trajectory_reader.hpp"
#include "gran_sim_process.hpp"
#include "sim_test_support.hpp"

namespace gran::sim {
namespace {

std::int64_t stored_stride(const std::filesystem::path& file) {
  const auto value = formats::TrajectoryReader(file).parameter(
      std::string(formats::parameter_keys::collision_log_every));
  return std::get<std::int64_t>(*value);
}

std::int64_t logged_rows(const std::filesystem::path& file) {
  return static_cast<std::int64_t>(formats::TrajectoryReader(file).info().collision_count);
}

// N = 200 at nu = 0.5 for 1000 sigma/v0: the Enskog estimate is about 3.5e5 collisions at
// T0 = 1 (stride 1, every one logged) but 1.9e6 at T = 30 (stride 2). The undriven run at
// T0 = 1 is the control: stride 1.
std::vector<std::string> hot_run(const std::filesystem::path& out) {
  return {"--particles",
          "200",
          "--packing",
          "0.5",
          "--initial-temperature",
          "1",
          "--duration",
          "1000",
          "--frame-interval",
          "100",
          "--collision-log",
          "auto",
          "--seed",
          "4",
          "--quiet",
          "-o",
          out.string()};
}

TEST(CollisionLogAuto, SizedForTheTargetTemperature) {
  test::TempDir dir;
  const auto file = dir / "run.h5";
  std::vector<std::string> args = hot_run(file);
  args.insert(args.end(), {"--forcing", "white-noise", "--target-temperature", "30"});
  const test::Result r = test::run_gran_sim(args, dir / "err");
  ASSERT_EQ(r.exit_code, 0) << r.error_output;
  EXPECT_GE(stored_stride(file), 2);  // T0 = 1 gave 1: every collision
  // The log holds about 1e6 rows, not the 2e6 collisions of the run: within 40 %, the
  // accuracy of the Enskog rate with Henderson's contact value for a driven gas.
  EXPECT_GT(logged_rows(file), 600000);
  EXPECT_LT(logged_rows(file), 1400000);
}

TEST(CollisionLogAuto, AnUndrivenRunAtT0LogsEveryCollision) {
  test::TempDir dir;
  const auto file = dir / "run.h5";
  const test::Result r = test::run_gran_sim(hot_run(file), dir / "err");
  ASSERT_EQ(r.exit_code, 0) << r.error_output;
  EXPECT_EQ(stored_stride(file), 1);
}

TEST(CollisionLogAuto, SizedForTheSteadyStateWithoutATarget) {
  test::TempDir dir;
  const auto file = dir / "run.h5";
  std::vector<std::string> args = hot_run(file);
  args.insert(args.end(),
              {"--forcing", "boltzmann", "--bath-particles", "4", "--bath-temperature", "30"});
  const test::Result r = test::run_gran_sim(args, dir / "err");
  ASSERT_EQ(r.exit_code, 0) << r.error_output;
  EXPECT_GE(stored_stride(file), 2);
  EXPECT_GT(logged_rows(file), 600000);
  EXPECT_LT(logged_rows(file), 1400000);
}

}  // namespace
}  // namespace gran::sim
