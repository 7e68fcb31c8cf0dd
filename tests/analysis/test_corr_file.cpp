// gran-analyze corr end to end on synthetic trajectory files: the driver's tables against the
// kernel, several files in one output, and every bad input with its message and exit code.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <random>
#include <sstream>

#include "analysis_files.hpp"
#include "corr_test_support.hpp"
#include "gran/analysis/block_average.hpp"
#include "gran/analysis/corr_run.hpp"
#include "gran/formats/error.hpp"

namespace gran::analysis {
namespace {

using test::TempDir;

std::vector<formats::Frame> random_frames(std::size_t frames, std::size_t n, double box,
                                          unsigned seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> g(0.0, 1.0);
  std::vector<formats::Frame> out;
  for (std::size_t f = 0; f < frames; ++f) {
    formats::Frame frame = test::random_positions(n, box, rng);
    for (auto& v : frame.velocity) v = {g(rng) + 0.3, g(rng)};  // a drift the default removes
    out.push_back(frame);
  }
  return out;
}

// Two files of different box size -> two tables (corr.csv, corr.run1.correlation.csv); each
// equals the kernel run directly on the same frames (ratio of sums over frames; block errors
// from block_ratio).
TEST(CorrFile, SeveralFilesGiveOneTableEach) {
  TempDir dir;
  const auto small = random_frames(6, 300, 20.0, 1);
  const auto large = random_frames(6, 600, 28.0, 2);
  test::write_trajectory(dir / "small.h5", small);
  test::write_trajectory(dir / "large.h5", large);
  CorrConfig config;
  config.inputs = {dir / "small.h5", dir / "large.h5"};
  config.output = dir / "corr.csv";
  config.dr = 0.5;
  config.frames = "1:";
  config.blocks = 5;
  std::ostringstream summary;
  run_corr(config, summary);
  EXPECT_NE(summary.str().find("small.h5"), std::string::npos) << summary.str();

  const auto tables = test::read_csv(config.output);
  ASSERT_EQ(tables.size(), 2u);
  const auto& t0 = tables.at("run0/correlation");
  const auto& t1 = tables.at("run1/correlation");
  EXPECT_EQ(t0.columns.at("r").size(), 20u);  // L/2 = 10 by default, dr = 0.5
  EXPECT_EQ(t1.columns.at("r").size(), 28u);
  EXPECT_EQ(t0.attributes.at("frames_used"), "5");
  EXPECT_EQ(t0.attributes.at("method"), "exact");      // auto, r_max = 10 <= exact_up_to
  EXPECT_EQ(t1.attributes.at("method"), "exact+fft");  // auto, r_max = 14

  VelocityCorrelationConfig p;
  p.dr = 0.5;
  p.r_max = 10.0;
  VelocityCorrelation corr(p);
  for (std::size_t f = 1; f < small.size(); ++f) corr.accumulate(small[f]);
  const auto par = corr.par();
  const auto perp = corr.perp();
  for (std::size_t b = 2; b < corr.bins(); ++b) {
    EXPECT_NEAR(t0.columns.at("par")[b], par[b], 1e-12) << b;
    EXPECT_NEAR(t0.columns.at("perp")[b], perp[b], 1e-12) << b;
    std::vector<double> num, den;
    for (const auto& s : corr.per_frame()) {
      num.push_back(s.par[b]);
      den.push_back(s.pairs[b]);
    }
    EXPECT_NEAR(t0.columns.at("par_error")[b], block_ratio(num, den, 5).error, 1e-12) << b;
    EXPECT_GT(t0.columns.at("par_error")[b], 0.0);
  }
  // Also HDF5.
  config.output = dir / "corr.h5";
  run_corr(config, summary);
  EXPECT_TRUE(std::filesystem::exists(config.output));
}

// Each bad input gives a message naming the file and what is wrong.
TEST(CorrFile, BadInputsGiveClearErrors) {
  TempDir dir;
  const auto frames = random_frames(3, 50, 10.0, 3);
  test::write_trajectory(dir / "good.h5", frames);
  test::write_trajectory(dir / "novel.h5", frames);
  test::remove_link(dir / "novel.h5", "/particles/disks/velocity");
  test::write_trajectory(dir / "empty.h5", {});
  CorrConfig config;
  config.output = dir / "out.csv";
  std::ostringstream summary;
  auto message = [&](auto&& expect_throw) -> std::string {
    try {
      expect_throw();
    } catch (const formats::FormatError& e) {
      return std::string("FormatError: ") + e.what();
    } catch (const std::invalid_argument& e) {
      return std::string("invalid_argument: ") + e.what();
    }
    return "no error";
  };
  config.inputs = {dir / "novel.h5"};
  std::string m = message([&] { run_corr(config, summary); });
  EXPECT_NE(m.find("FormatError: " + (dir / "novel.h5").string()), std::string::npos) << m;
  EXPECT_NE(m.find("/particles/disks/velocity"), std::string::npos) << m;

  config.inputs = {dir / "empty.h5"};
  m = message([&] { run_corr(config, summary); });
  EXPECT_NE(m.find("FormatError: " + (dir / "empty.h5").string()), std::string::npos) << m;
  EXPECT_NE(m.find("/particles/disks/position: expected at least one frame, found 0"),
            std::string::npos)
      << m;

  config.inputs = {dir / "good.h5"};
  config.frames = "2:10";
  m = message([&] { run_corr(config, summary); });
  EXPECT_NE(m.find("invalid_argument: " + (dir / "good.h5").string()), std::string::npos) << m;
  EXPECT_NE(m.find("--frames"), std::string::npos) << m;

  config.frames = "1:1";  // zero frames selected
  m = message([&] { run_corr(config, summary); });
  EXPECT_NE(m.find("--frames"), std::string::npos) << m;

  config.frames = ":";
  config.r_max = 5.5;
  m = message([&] { run_corr(config, summary); });
  EXPECT_NE(m.find("invalid_argument: --rmax"), std::string::npos) << m;
  EXPECT_NE(m.find("good.h5"), std::string::npos) << m;

  config.r_max.reset();
  config.output = dir / "out.txt";
  m = message([&] { run_corr(config, summary); });
  EXPECT_NE(m.find("-o"), std::string::npos) << m;
  EXPECT_FALSE(std::filesystem::exists(dir / "out.txt"));
}

// The command line maps bad data to exit 3 and bad usage to exit 2, with the message on
// stderr naming the file.
TEST(CorrFile, CommandLineExitCodes) {
  TempDir dir;
  const auto frames = random_frames(3, 50, 10.0, 4);
  test::write_trajectory(dir / "novel.h5", frames);
  test::remove_link(dir / "novel.h5", "/particles/disks/velocity");
  test::write_trajectory(dir / "good.h5", frames);
  const std::string exe = GRAN_ANALYZE;
  const std::string err = (dir / "stderr.txt").string();
  auto run = [&](const std::string& args) {
    const int status = std::system((exe + " " + args + " 2> " + err + " > /dev/null").c_str());
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  };
  auto stderr_text = [&] {
    std::ifstream in(err);
    return std::string(std::istreambuf_iterator<char>(in), {});
  };
  EXPECT_EQ(run("corr " + (dir / "novel.h5").string() + " -o " + (dir / "o.h5").string()), 3);
  EXPECT_NE(stderr_text().find("gran-analyze corr: error: " + (dir / "novel.h5").string()),
            std::string::npos)
      << stderr_text();
  EXPECT_EQ(run("corr " + (dir / "good.h5").string() + " --rmax 6 -o " + (dir / "o.h5").string()),
            2);
  EXPECT_NE(stderr_text().find("--rmax"), std::string::npos) << stderr_text();
  EXPECT_EQ(
      run("corr " + (dir / "good.h5").string() + " --frames 7: -o " + (dir / "o.h5").string()), 2);
  EXPECT_EQ(
      run("corr " + (dir / "good.h5").string() + " --method direct -o " + (dir / "o.h5").string()),
      2);
  EXPECT_EQ(run("corr " + (dir / "good.h5").string() + " -o " + (dir / "o.csv").string()), 0);
  EXPECT_TRUE(std::filesystem::exists(dir / "o.csv"));
}

}  // namespace
}  // namespace gran::analysis
