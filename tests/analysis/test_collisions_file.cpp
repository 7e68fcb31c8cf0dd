// gran-analyze collisions on synthetic trajectory files: T from the observables over the
// collision window, the elastic law recovered through the file, and bad inputs.

#include <gtest/gtest.h>

#include <cstdlib>
#include <random>
#include <sstream>

#include "analysis_files.hpp"
#include "collision_samples.hpp"
#include "corr_test_support.hpp"
#include "gran/analysis/collisions_run.hpp"
#include "gran/formats/error.hpp"

namespace gran::analysis {
namespace {

using test::TempDir;

std::vector<formats::Frame> frames(std::size_t count, std::size_t n, double box) {
  std::mt19937_64 rng(9);
  std::vector<formats::Frame> out;
  for (std::size_t f = 0; f < count; ++f) out.push_back(test::random_positions(n, box, rng));
  return out;
}

TEST(CollisionsFile, FrameWindowCoversTheLoggedCollisions) {
  const std::vector<double> times{0.0, 1.0, 2.0, 3.0, 4.0};
  EXPECT_EQ(frame_window(times, 0.5, 2.5).first, 1u);
  EXPECT_EQ(frame_window(times, 0.5, 2.5).last, 3u);
  EXPECT_EQ(frame_window(times, 1.0, 2.0).first, 1u);  // intervals are (t[k-1], t[k]]
  EXPECT_EQ(frame_window(times, 1.0, 2.0).last, 2u);
  EXPECT_EQ(frame_window(times, 3.5, 9.0).first, 4u);  // clipped to the last interval
  EXPECT_EQ(frame_window(times, 3.5, 9.0).last, 4u);
  EXPECT_THROW(frame_window({0.0}, 0.0, 0.0), std::invalid_argument);
}

// 1e5 collisions drawn from the elastic law at T = 2.5, logged over frames 0..10 whose
// observables say T = 2.5 between t = 2 and 8 and T = 100 outside (so the time window
// matters). The result must report T = 2.5 exactly, <v_c^2>/T within 5 block errors of 6, and
// a Hellinger distance below 3 sqrt(bins / (8 n)).
TEST(CollisionsFile, ElasticLogThroughTheFile) {
  TempDir dir;
  const double t = 2.5;
  auto log = test::elastic_log(100000, t, 21);
  for (std::size_t k = 0; k < log.size(); ++k) {
    log[k].time = 2.0 + 6.0 * (static_cast<double>(k) + 0.5) / static_cast<double>(log.size());
    log[k].j = 1;
  }
  const auto fs = frames(11, 20, 10.0);
  {
    auto writer = formats::TrajectoryWriter::create(dir / "run.h5", test::header(20, 10.0, true));
    writer.append_collisions(log);
    for (std::size_t k = 0; k < fs.size(); ++k) {
      formats::Frame f = fs[k];
      f.time = static_cast<double>(k);
      const double tk = (k >= 3 && k <= 8) ? t : 100.0;
      writer.write_frame(f, test::observables(20, tk, k == 0 ? 0.0 : 1.0));
    }
  }
  CollisionsConfig config;
  config.inputs = {dir / "run.h5", dir / "run.h5"};
  config.output = dir / "collisions.csv";
  std::ostringstream summary;
  run_collisions(config, summary);
  EXPECT_NE(summary.str().find("<v_c^2>/T"), std::string::npos) << summary.str();
  const auto tables = test::read_csv(config.output);
  ASSERT_EQ(tables.size(), 2u);
  const auto& table = tables.at("run0/collisions");
  EXPECT_NEAR(std::stod(table.attributes.at("temperature")), t, 1e-12);
  EXPECT_EQ(table.attributes.at("temperature_first_frame"), "3");
  EXPECT_EQ(table.attributes.at("temperature_last_frame"), "8");
  const double vc2 = std::stod(table.attributes.at("vc2_over_T"));
  const double vc2_err = std::stod(table.attributes.at("vc2_over_T_error"));
  EXPECT_NEAR(vc2, 6.0, 5 * vc2_err);
  const auto bins = static_cast<double>(table.columns.at("x").size());
  EXPECT_EQ(bins, 80);
  EXPECT_LT(std::stod(table.attributes.at("hellinger_vc")), 3 * std::sqrt(bins / (8 * 1e5)));
  EXPECT_LT(std::stod(table.attributes.at("hellinger_u")), 3 * std::sqrt(bins / (8 * 1e5)));
  config.output = dir / "collisions.h5";
  run_collisions(config, summary);
  EXPECT_TRUE(std::filesystem::exists(config.output));
}

TEST(CollisionsFile, NoCollisionLogSaysHowToRecordOne) {
  TempDir dir;
  test::write_trajectory(dir / "nolog.h5", frames(3, 20, 10.0));
  CollisionsConfig config;
  config.inputs = {dir / "nolog.h5"};
  config.output = dir / "out.h5";
  std::ostringstream summary;
  try {
    run_collisions(config, summary);
    FAIL() << "no error";
  } catch (const formats::FormatError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find((dir / "nolog.h5").string() + ": /events/collisions"), std::string::npos) << m;
    EXPECT_NE(m.find("gran-sim"), std::string::npos) << m;
    EXPECT_NE(m.find("--collision-log"), std::string::npos) << m;
  }
  // An empty log (table present, no rows) is refused too, and exit code 3 on the command line.
  test::write_trajectory(dir / "emptylog.h5", frames(3, 20, 10.0), 1.0, {}, true);
  config.inputs = {dir / "emptylog.h5"};
  EXPECT_THROW(run_collisions(config, summary), formats::FormatError);
  const std::string command = std::string(GRAN_ANALYZE) + " collisions " +
                              (dir / "nolog.h5").string() + " -o " + (dir / "o.h5").string() +
                              " 2> /dev/null";
  const int status = std::system(command.c_str());
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 3);
  config.output = dir / "out.dat";
  EXPECT_THROW(run_collisions(config, summary), std::invalid_argument);
}

}  // namespace
}  // namespace gran::analysis
