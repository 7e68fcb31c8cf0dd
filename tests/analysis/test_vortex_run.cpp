// gran-analyze vortex's driver (vortex_run.hpp) on trajectory files written with
// formats::TrajectoryWriter: frame selection, lag rounding, lags in collision times, table
// layout, agreement with the kernel fed directly, and bad input.

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <string>

#include "../common/temp_dir.hpp"
#include "gran/analysis/centre_of_mass.hpp"
#include "gran/analysis/flow_field.hpp"
#include "gran/analysis/vortex_run.hpp"
#include "gran/formats/error.hpp"
#include "gran/formats/observables.hpp"
#include "gran/formats/trajectory_writer.hpp"
#include "result_lookup.hpp"

namespace gran::analysis {
namespace {

namespace fs = std::filesystem;

using gran::test_support::column;
using gran::test_support::table;
using gran::test_support::TempDir;

constexpr std::size_t particles = 400;
constexpr double box = 30.0;
constexpr double interval = 0.5;      // sigma/v0 between frames
constexpr double collisions = 100.0;  // per interval: omega = 2 * 100 / (400 * 0.5) = 1

/// Ballistic frames from random positions and velocities; the observables say 100 collisions
/// per interval, i.e. a mean collision time of exactly 1 sigma/v0.
std::vector<formats::Frame> write_trajectory(const fs::path& path, std::size_t frames) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> where(0.0, box);
  std::normal_distribution<double> gauss(0.0, 1.0);
  formats::Frame frame;
  frame.box = {box, box};
  for (std::size_t i = 0; i < particles; ++i) {
    frame.position.emplace_back(where(rng), where(rng));
    frame.velocity.emplace_back(gauss(rng), gauss(rng));
  }
  formats::TrajectoryHeader header;
  header.particle_count = particles;
  namespace obs = formats::observables;
  header.observables = {
      {std::string(obs::interval_duration.name), std::string(obs::interval_duration.unit),
       std::string(obs::interval_duration.meaning)},
      {std::string(obs::interval_collisions.name), std::string(obs::interval_collisions.unit),
       std::string(obs::interval_collisions.meaning)}};
  header.creator_version = "test";
  auto writer = formats::TrajectoryWriter::create(path, header);
  std::vector<formats::Frame> written;
  frame.image.assign(particles, Eigen::Vector2i::Zero());  // the frames drift: kept unwrapped
  for (std::size_t k = 0; k < frames; ++k) {
    frame.step = static_cast<std::int64_t>(k);
    frame.time = interval * static_cast<double>(k);
    const std::vector<double> values = {k == 0 ? 0.0 : interval, k == 0 ? 0.0 : collisions};
    writer.write_frame(frame, values);
    written.push_back(frame);
    for (std::size_t i = 0; i < particles; ++i) {
      Eigen::Vector2d& p = frame.position[i];
      p += frame.velocity[i] * interval;
      const Eigen::Vector2i wraps = (p / box).array().floor().cast<int>();
      p -= wraps.cast<double>() * box;
      frame.image[i] += wraps;
    }
  }
  writer.close();
  return written;
}

TEST(VortexRun, LagsAreRoundedToFramesAndCountedInCollisionTimes) {
  TempDir dir;
  const auto frames = write_trajectory(dir / "traj.h5", 12);
  VortexConfig config;
  config.inputs = {dir / "traj.h5"};
  config.extent = 6.0;
  config.bin = 1.0;
  config.lags = {0.0, 1.2};  // 1.2 / 0.5 = 2.4 -> 2 frames = 1.0 sigma/v0
  std::ostringstream out;
  const formats::ResultSet results = compute_vortex(config, out);
  EXPECT_EQ(results.kind, "vortex");
  const auto& summary = table(results, "run0/summary");
  EXPECT_EQ(column(summary, "lag_frames"), (std::vector<double>{0.0, 2.0}));
  EXPECT_DOUBLE_EQ(column(summary, "lag_time")[1], 1.0);
  EXPECT_DOUBLE_EQ(column(summary, "lag_collision_times")[1], 1.0);  // tau_c = 1 sigma/v0
  // Default selection: every frame of a 12-frame file; the lag leaves 10 origins.
  EXPECT_EQ(column(summary, "origins"), (std::vector<double>{12.0, 10.0}));
  EXPECT_NE(out.str().find("origin speed"), std::string::npos);
  EXPECT_NE(out.str().find("ratio"), std::string::npos);

  // The lagged table is exactly the kernel fed with frame pairs (k, k + 2).
  FlowField direct({.extent = 6.0, .bin = 1.0});
  // The frames drift: the pass follows their centre of mass (centre_of_mass.hpp).
  const auto centre = [&](std::size_t k) { return file_centre_of_mass(frames[k], "test", ""); };
  for (std::size_t k = 0; k + 2 < frames.size(); ++k) {
    direct.accumulate(frames[k], frames[k + 2], centre(k + 2) - centre(k));
  }
  const FlowFieldResult expected = direct.result(10);
  const auto& lagged = table(results, "run0/lag1");
  const auto& u_x = column(lagged, "u_x");
  const auto& count = column(lagged, "count");
  ASSERT_EQ(u_x.size(), expected.u_x.size());
  for (std::size_t b = 0; b < u_x.size(); ++b) {
    ASSERT_DOUBLE_EQ(count[b], expected.count[b]);
    ASSERT_DOUBLE_EQ(u_x[b], expected.u_x[b]);
  }
  EXPECT_DOUBLE_EQ(column(summary, "origin_speed")[1], expected.origin.mean);
  // Ballistic motion keeps every velocity: the own velocity at t' equals |v(t)|.
  EXPECT_NEAR(column(summary, "origin_speed")[1], column(summary, "origin_speed")[0], 0.02);
}

TEST(VortexRun, FrameSelectionAndOutputFiles) {
  TempDir dir;
  write_trajectory(dir / "a.h5", 6);
  write_trajectory(dir / "b.h5", 6);
  VortexConfig config;
  config.inputs = {dir / "a.h5", dir / "b.h5"};
  config.extent = 5.0;
  config.bin = 0.5;
  config.frames = "1:6:2";
  for (const char* name : {"out.h5", "out.csv"}) {
    config.output = dir / name;
    std::ostringstream out;
    run_vortex(config, out);
    EXPECT_TRUE(fs::exists(config.output));
    EXPECT_GT(fs::file_size(config.output), 1000u);
  }
  std::ostringstream out;
  const formats::ResultSet results = compute_vortex(config, out);
  EXPECT_EQ(column(table(results, "run1/summary"), "origins")[0], 3.0);  // frames 1, 3, 5
  const auto& field = table(results, "run0/lag0");
  EXPECT_EQ(column(field, "x").size(), 21u * 21u);
  EXPECT_EQ(std::get<std::string>(field.attributes.at("frame_selection")), "1:6:2");
  std::ifstream csv(dir / "out.csv");
  std::stringstream text;
  text << csv.rdbuf();
  EXPECT_NE(text.str().find("stream_function"), std::string::npos);
}

TEST(VortexRun, BadInputNamesTheFileAndTheProblem) {
  TempDir dir;
  write_trajectory(dir / "short.h5", 3);
  {
    std::ofstream garbage(dir / "novel.h5");
    garbage << "not an HDF5 file\n";
  }
  VortexConfig config;
  config.extent = 5.0;
  std::ostringstream out;

  config.inputs = {dir / "novel.h5"};
  try {
    (void)compute_vortex(config, out);
    FAIL() << "expected a FormatError";
  } catch (const formats::FormatError& e) {
    EXPECT_NE(std::string(e.what()).find("novel.h5"), std::string::npos) << e.what();
  }

  config.inputs = {dir / "missing.h5"};
  EXPECT_THROW((void)compute_vortex(config, out), formats::FormatError);

  config.inputs = {dir / "short.h5"};
  // compute_vortex refuses config with a std::invalid_argument naming `option` and the file.
  const auto expect_refused = [&](const std::string& option) {
    try {
      (void)compute_vortex(config, out);
      FAIL() << "expected std::invalid_argument";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(option), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("short.h5"), std::string::npos) << e.what();
    }
  };
  config.lags = {5.0};  // 10 frames later: beyond a 3-frame file
  ASSERT_NO_FATAL_FAILURE(expect_refused("--lag"));
  config.lags = {-1.0};
  EXPECT_THROW((void)compute_vortex(config, out), std::invalid_argument);
  config.lags = {};
  config.extent = 12.0;  // half-diagonal 17.7 > 15 = L / 2
  ASSERT_NO_FATAL_FAILURE(expect_refused("--extent"));
}

}  // namespace
}  // namespace gran::analysis
