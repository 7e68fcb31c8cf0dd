// gran-analyze currents on synthetic trajectory files: the command line's exit codes and
// messages for bad input (no velocities, unequal frame spacing, --max-lag beyond the file, bad
// --wave-vectors / --kmax / --fit-until), and --frames with a step (lags in selected frames).

#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdlib>
#include <fstream>
#include <random>

#include "analysis_files.hpp"
#include "gran/analysis/currents_run.hpp"

namespace gran::analysis {
namespace {

using test::TempDir;

/// Frames of `n` random particles with Gaussian velocities at the given times.
void write_frames(const std::filesystem::path& path, const std::vector<double>& times,
                  std::size_t n = 120, double box = 15.0) {
  std::mt19937_64 rng(9);
  std::uniform_real_distribution<double> u(0.0, box);
  std::normal_distribution<double> g(0.0, 1.0);
  auto writer = formats::TrajectoryWriter::create(path, test::header(n, box, false));
  for (std::size_t k = 0; k < times.size(); ++k) {
    formats::Frame f;
    f.step = static_cast<std::int64_t>(k);
    f.time = times[k];
    f.box = {box, box};
    for (std::size_t i = 0; i < n; ++i) {
      f.position.emplace_back(u(rng), u(rng));
      f.velocity.emplace_back(g(rng), g(rng));
    }
    const double dt = k == 0 ? 0.0 : times[k] - times[k - 1];
    writer.write_frame(f, test::observables(n, 1.0, dt));
  }
  writer.close();
}

std::vector<double> equally_spaced(std::size_t count, double dt) {
  std::vector<double> t;
  for (std::size_t k = 0; k < count; ++k) t.push_back(static_cast<double>(k) * dt);
  return t;
}

class CurrentsCli : public ::testing::Test {
 protected:
  int run(const std::string& args) {
    const std::string command = std::string(GRAN_ANALYZE) + " currents " + args + " -o " +
                                (dir / "out.h5").string() + " 2> " + err() + " > " + out();
    const int status = std::system(command.c_str());
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  }
  std::string text(const std::string& path) const {
    std::ifstream in(path);
    return std::string(std::istreambuf_iterator<char>(in), {});
  }
  std::string err() const { return (dir / "stderr.txt").string(); }
  std::string out() const { return (dir / "stdout.txt").string(); }
  void expect_error(const std::string& args, int status, const std::string& message) {
    EXPECT_EQ(run(args), status) << args;
    EXPECT_NE(text(err()).find(message), std::string::npos) << args << "\n" << text(err());
  }
  TempDir dir;
};

TEST_F(CurrentsCli, BadInputExitsNamingTheOptionOrTheFile) {
  const std::string good = (dir / "good.h5").string();
  write_frames(good, equally_spaced(40, 0.5));
  const std::string novel = (dir / "novel.h5").string();
  write_frames(novel, equally_spaced(40, 0.5));
  test::remove_link(novel, "/particles/disks/velocity");
  const std::string uneven = (dir / "uneven.h5").string();
  std::vector<double> times = equally_spaced(40, 0.5);
  for (std::size_t k = 20; k < times.size(); ++k) times[k] += 0.25;
  write_frames(uneven, times);

  EXPECT_EQ(run(good + " --max-lag 2"), 0) << text(err());
  EXPECT_NE(text(out()).find("good.h5: N = 120, L = 15, 1 seed(s), 40 frame(s), interval 0.5, "
                             "max lag 2 (4 frames)"),
            std::string::npos)
      << text(out());
  expect_error(novel, 3, novel + ": /particles/disks/velocity: expected");
  expect_error(uneven, 3,
               uneven +
                   ": /particles/disks/position/time: expected equally spaced frame times "
                   "for the time lags of currents (--max-lag)");
  expect_error(good + " --max-lag 25", 2,
               good +
                   ": --max-lag 25: is 50 frame intervals of 0.5 sigma/v0; the 40 selected "
                   "frames hold lags of at most 39");
  expect_error(good + " --max-lag 0.1", 2, "--max-lag: 0.1 sigma/v0 is less than one frame");
  expect_error(good + " --wave-vectors 0", 2, "--wave-vectors: expected 1 to 5000");
  expect_error(good + " --kmax 0.01", 2, "--kmax: 0.01 is below the smallest wave number");
  expect_error(good + " --kmax 1 --wave-vectors 4", 2, "--wave-vectors excludes --kmax");
  expect_error(good + " --fit-until -1", 2, "--fit-until: expected a positive time");
  expect_error(good + " --frames 5:6", 2, good + ": --frames 5:6: selects 1 frame");
}

// --frames 0::2 doubles the interval: the lags are in selected frames.
TEST_F(CurrentsCli, FramesWithAStepLagSelectedFrames) {
  const std::string good = (dir / "good.h5").string();
  write_frames(good, equally_spaced(40, 0.5));
  CurrentsConfig config;
  config.inputs = {good};
  config.output = dir / "o.h5";
  config.frames = "0::2";
  config.max_lag = 3.0;
  std::ostringstream summary;
  const formats::ResultSet results = currents_results(config, summary);
  ASSERT_EQ(results.tables.size(), 2u);
  EXPECT_EQ(results.tables[0].name, "run0/currents");
  EXPECT_EQ(results.tables[1].name, "run0/viscosity");
  EXPECT_EQ(std::get<double>(results.tables[0].attributes.at("interval")), 1.0);
  EXPECT_EQ(std::get<std::int64_t>(results.tables[0].attributes.at("lag_frames")), 3);
  EXPECT_EQ(std::get<std::int64_t>(results.tables[0].attributes.at("origins")), 17);
}

}  // namespace
}  // namespace gran::analysis
