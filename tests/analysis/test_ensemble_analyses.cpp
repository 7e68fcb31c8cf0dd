// --ensemble of corr, collisions, vortex and pressure on real gran-sim runs: two seeds of one
// white-noise state and one run of another packing (GRAN_ENSEMBLE_DIR/{w1,w2,v}.h5, made by the
// ensemble_analyses_* fixtures), and the pressure estimator's series on synthetic intervals.
// The expected values are computed here from the files by a second route (the kernels fed
// directly, or the sums of the observables); equal sums in another order agree to 1e-10.

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <sstream>
#include <string>

#include "gran/analysis/block_average.hpp"
#include "gran/analysis/collisions_run.hpp"
#include "gran/analysis/corr_run.hpp"
#include "gran/analysis/pressure_run.hpp"
#include "gran/analysis/trajectory_pass.hpp"
#include "gran/analysis/vortex_run.hpp"
#include "gran/formats/observables.hpp"
#include "result_lookup.hpp"

namespace gran::analysis {
namespace {

using gran::test_support::column;

const std::filesystem::path dir = GRAN_ENSEMBLE_DIR;
const std::filesystem::path w1 = dir / "w1.h5";
const std::filesystem::path w2 = dir / "w2.h5";
const std::filesystem::path other = dir / "v.h5";

template <class T>
T attribute(const formats::ResultTable& table, const std::string& name) {
  return std::get<T>(table.attributes.at(name));
}

void expect_relative(double value, double expected, const std::string& what) {
  EXPECT_NEAR(value, expected, 1e-10 * std::abs(expected)) << what;
}

/// Every column of `a` equals `b`'s (NaN where b has NaN).
void expect_same_columns(const formats::ResultTable& a, const formats::ResultTable& b) {
  ASSERT_EQ(a.columns.size(), b.columns.size());
  for (std::size_t c = 0; c < a.columns.size(); ++c) {
    const auto& x = a.columns[c].values;
    const auto& y = b.columns[c].values;
    ASSERT_EQ(x.size(), y.size()) << a.columns[c].name;
    for (std::size_t k = 0; k < x.size(); ++k) {
      EXPECT_TRUE(x[k] == y[k] || (std::isnan(x[k]) && std::isnan(y[k])))
          << a.name << ": " << a.columns[c].name << "[" << k << "]";
    }
  }
}

/// The tables of gran-analyze `kind` through the shared pass (nothing written).
template <class Config, class Analyze>
formats::ResultSet results(Config config, const std::vector<std::filesystem::path>& files,
                           bool ensemble, Analyze analyze) {
  config.inputs = files;
  config.output = dir / "unused.h5";
  config.ensemble = ensemble;
  std::ostringstream summary;
  return analyze(config, summary);
}

TEST(EnsembleCorr, SeedsOfOneStateGiveOneTableOfThePooledFrames) {
  CorrConfig config;
  config.blocks = 3;
  config.dr = 1.0;
  const formats::ResultSet r = results(config, {w1, other, w2}, true, corr_results);
  ASSERT_EQ(r.tables.size(), 2u);  // the two states
  EXPECT_EQ(r.tables[0].name, "run0/correlation");
  EXPECT_EQ(attribute<std::int64_t>(r.tables[0], "seeds"), 2);
  EXPECT_EQ(attribute<std::int64_t>(r.tables[1], "seeds"), 1);
  EXPECT_EQ(attribute<std::string>(r.tables[0], "source_file"), w1.string() + " " + w2.string());

  // The kernel fed both files' frames, the second as a further series.
  VelocityCorrelationConfig kernel;
  kernel.dr = 1.0;
  kernel.r_max = column(r.tables[0], "r_upper").back();
  auto feed = [&](const std::filesystem::path& file) {
    VelocityCorrelation corr(kernel);
    const formats::TrajectoryReader reader(file);
    for (std::size_t f = 0; f < reader.info().frame_count; ++f)
      corr.accumulate(reader.read_frame(f));
    return corr;
  };
  VelocityCorrelation both = feed(w1);
  both.append(feed(w2));
  const CorrelationResult expected = both.result(3);
  const auto& par = column(r.tables[0], "par");
  const auto& perp_error = column(r.tables[0], "perp_error");
  for (std::size_t bin = 1; bin < par.size(); ++bin) {
    expect_relative(par[bin], expected.par[bin], "par bin " + std::to_string(bin));
    expect_relative(perp_error[bin], expected.perp_error[bin], "perp_error " + std::to_string(bin));
  }
  EXPECT_EQ(attribute<std::int64_t>(r.tables[0], "frames_used"),
            static_cast<std::int64_t>(expected.frames));
}

TEST(EnsembleCorr, OneFileEqualsThePlainTable) {
  CorrConfig config;
  config.blocks = 3;
  const formats::ResultSet plain = results(config, {w1}, false, corr_results);
  const formats::ResultSet ensemble = results(config, {w1}, true, corr_results);
  expect_same_columns(plain.tables.at(0), ensemble.tables.at(0));
  EXPECT_EQ(attribute<std::int64_t>(ensemble.tables[0], "seeds"), 1);
}

/// The time-weighted T of the intervals ending in frames first..last of `file`.
std::pair<double, double> energy_and_duration(const std::filesystem::path& file, std::int64_t first,
                                              std::int64_t last) {
  namespace obs = formats::observables;
  const formats::TrajectoryReader reader(file);
  const auto energy = reader.observable(std::string(obs::interval_thermal_energy_integral.name));
  const auto duration = reader.observable(std::string(obs::interval_duration.name));
  double e = 0.0, d = 0.0;
  for (auto k = static_cast<std::size_t>(first); k <= static_cast<std::size_t>(last); ++k) {
    e += energy[k] / static_cast<double>(reader.info().particle_count);
    d += duration[k];
  }
  return {e, d};
}

TEST(EnsembleCollisions, SeedsShareTheTemperatureOfAllTheirWindowsAndPoolTheirLogs) {
  CollisionsConfig config;
  config.blocks = 4;
  const formats::ResultSet plain = results(config, {w1, w2}, false, collisions_results);
  const formats::ResultSet r = results(config, {w1, w2, other}, true, collisions_results);
  ASSERT_EQ(r.tables.size(), 2u);
  const formats::ResultTable& t = r.tables[0];
  EXPECT_EQ(attribute<std::int64_t>(t, "seeds"), 2);
  EXPECT_EQ(attribute<std::int64_t>(t, "collisions_used"),
            attribute<std::int64_t>(plain.tables[0], "collisions_used") +
                attribute<std::int64_t>(plain.tables[1], "collisions_used"));
  // T over both windows: the seeds' energy and duration sums added.
  double e = 0.0, d = 0.0;
  for (const auto& seed : plain.tables) {
    const auto [se, sd] =
        energy_and_duration(std::get<std::string>(seed.attributes.at("source_file")),
                            attribute<std::int64_t>(seed, "temperature_first_frame"),
                            attribute<std::int64_t>(seed, "temperature_last_frame"));
    expect_relative(attribute<double>(seed, "temperature"), se / sd, "seed T");
    e += se;
    d += sd;
  }
  expect_relative(attribute<double>(t, "temperature"), e / d, "ensemble T");
  // The density is normalised over the pooled log: it integrates to 1 - overflow.
  const auto& p = column(t, "p_vc");
  double integral = 0.0;
  for (double value : p) integral += value * config.bin_width;
  EXPECT_NEAR(integral, 1.0 - attribute<double>(t, "overflow_vc"), 1e-9);
  // Errors from 4 blocks in each of the two seeds: finite.
  EXPECT_TRUE(std::isfinite(attribute<double>(t, "vc2_over_T_error")));
}

TEST(EnsembleVortex, EachLagPoolsTheOriginsOfEverySeed) {
  VortexConfig config;
  config.extent = 5.0;
  config.lags = {0.0, 1.0};
  config.frames = "0:40:2";
  config.error_blocks = 3;
  const formats::ResultSet plain = results(config, {w1, w2}, false, compute_vortex);
  const formats::ResultSet r = results(config, {w2, other, w1}, true, compute_vortex);
  // run0: lag0, lag1, summary of the white-noise state; run1 the same for the other state.
  ASSERT_EQ(r.tables.size(), 6u);
  EXPECT_EQ(r.tables[0].name, "run0/lag0");
  EXPECT_EQ(r.tables[3].name, "run1/lag0");
  EXPECT_EQ(attribute<std::int64_t>(r.tables[0], "seeds"), 2);
  for (std::size_t lag = 0; lag < 2; ++lag) {
    const auto& pooled = column(r.tables[lag], "count");
    const auto& a = column(plain.tables[lag], "count");
    const auto& b = column(plain.tables[3 + lag], "count");
    for (std::size_t k = 0; k < pooled.size(); ++k) {
      EXPECT_EQ(pooled[k], a[k] + b[k]) << "lag " << lag << " bin " << k;
    }
    EXPECT_EQ(attribute<std::int64_t>(r.tables[lag], "frames_used"),
              attribute<std::int64_t>(plain.tables[lag], "frames_used") +
                  attribute<std::int64_t>(plain.tables[3 + lag], "frames_used"));
  }
}

TEST(EnsembleVortex, OneFileEqualsThePlainTables) {
  VortexConfig config;
  config.extent = 5.0;
  config.frames = "0:30";
  config.error_blocks = 3;
  const formats::ResultSet plain = results(config, {w1}, false, compute_vortex);
  const formats::ResultSet ensemble = results(config, {w1}, true, compute_vortex);
  ASSERT_EQ(plain.tables.size(), ensemble.tables.size());
  for (std::size_t k = 0; k < plain.tables.size(); ++k) {
    expect_same_columns(plain.tables[k], ensemble.tables[k]);
  }
}

PressureReport pressure_of(const std::vector<std::filesystem::path>& files, bool ensemble,
                           std::size_t blocks) {
  PressureConfig config;
  config.inputs = files;
  config.blocks = blocks;
  config.ensemble = ensemble;
  return compute_pressure(config);
}

TEST(EnsemblePressure, SeedsAreOneRunWhoseBlocksLieWithinEachSeed) {
  const PressureReport plain = pressure_of({w1, w2}, false, 4);
  const PressureReport r = pressure_of({w1, other, w2}, true, 4);
  ASSERT_EQ(r.runs.size(), 2u);
  const PressureRun& run = r.runs[0];
  ASSERT_EQ(run.seeds.size(), 2u);
  EXPECT_EQ(r.runs[1].seeds.size(), 1u);
  // Each seed keeps its own transient and window.
  for (std::size_t s = 0; s < 2; ++s) {
    EXPECT_EQ(run.seeds[s].first_frame, plain.runs[s].seeds[0].first_frame);
    EXPECT_EQ(run.seeds[s].intervals, plain.runs[s].result.intervals);
  }
  EXPECT_EQ(run.result.intervals, plain.runs[0].result.intervals + plain.runs[1].result.intervals);
  // Means from the pooled sums: the collision counts and durations add.
  expect_relative(run.result.collisions,
                  plain.runs[0].result.collisions + plain.runs[1].result.collisions, "collisions");
  expect_relative(run.result.duration,
                  plain.runs[0].result.duration + plain.runs[1].result.duration, "duration");
  // 4 blocks in each seed, those of seed s being the plain run's blocks; G's error is the
  // spread of all 8 block values.
  ASSERT_EQ(run.result.blocks.size(), 8u);
  std::vector<double> g;
  for (std::size_t b = 0; b < 8; ++b) {
    const PressureBlock& expected = plain.runs[b / 4].result.blocks[b % 4];
    expect_relative(run.result.blocks[b].g, expected.g, "block G");
    EXPECT_EQ(run.result.blocks[b].intervals, expected.intervals);
    g.push_back(run.result.blocks[b].g);
  }
  expect_relative(run.result.g.error, block_average(g, 8).error, "G error");
}

TEST(EnsemblePressure, FitUsesTheEnsembleErrors) {
  PressureConfig config;
  config.inputs = {w1, w2, other};
  config.blocks = 4;
  config.ensemble = true;
  config.fit = true;
  const PressureReport r = compute_pressure(config);
  ASSERT_EQ(r.fits.size(), 1u);
  ASSERT_EQ(r.fits[0].runs.size(), 2u);
  // Two runs: the line passes through both, its errors are the runs' G errors propagated.
  const double la = std::log2(r.runs[1].box_edge / r.fits[0].fit.l0);
  const double lb = std::log2(r.runs[0].box_edge / r.fits[0].fit.l0);
  const double slope_error =
      std::hypot(r.runs[0].result.g.error, r.runs[1].result.g.error) / std::abs(lb - la);
  expect_relative(r.fits[0].fit.b_error, slope_error, "b error from the ensemble G errors");
}

/// Intervals of constant rates with a slowly varying temperature (an AR(1) series of
/// correlation time `tau` intervals), so that the blocking check needs long blocks.
std::vector<IntervalSums> correlated_intervals(std::size_t count, double tau, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> noise;
  const double a = std::exp(-1.0 / tau);
  double x = 0.0;
  std::vector<IntervalSums> intervals;
  for (std::size_t k = 0; k < count; ++k) {
    x = a * x + std::sqrt(1.0 - a * a) * noise(rng);
    const double temperature = 1.0 + 0.05 * x;
    intervals.push_back({1.0, 100.0, 120.0, 100.0, 300.0 * (1.0 + 0.02 * x), 100.0 * temperature});
  }
  return intervals;
}

PressureEstimator estimator_of(const std::vector<IntervalSums>& intervals, std::size_t blocks) {
  PressureEstimator estimator({100, {20.0, 20.0}, 1.0, 1.0}, blocks);
  for (const auto& s : intervals) estimator.accumulate(s);
  return estimator;
}

/// The automatic choice of blocks over one AR(1) series (correlated_intervals).
PressureResult automatic_result(std::size_t count, double tau, unsigned seed) {
  return estimator_of(correlated_intervals(count, tau, seed), PressureEstimator::automatic_blocks)
      .result();
}

TEST(PressureSeries, BlocksNeverStraddleTwoSeries) {
  PressureEstimator both = estimator_of(correlated_intervals(30, 1.0, 1), 5);
  both.append(estimator_of(correlated_intervals(50, 1.0, 2), 5));
  EXPECT_EQ(both.series(), (std::vector<std::size_t>{30, 50}));
  const PressureResult r = both.result();
  ASSERT_EQ(r.blocks.size(), 10u);
  for (std::size_t b = 0; b < 10; ++b) EXPECT_EQ(r.blocks[b].intervals, b < 5 ? 6u : 10u);
  EXPECT_EQ(r.blocks_per_series, 5u);
  // The blocking levels stop where the shorter series no longer holds a block.
  EXPECT_EQ(r.blocking.back().length, 16u);
  EXPECT_THROW(both.append(PressureEstimator({101, {20.0, 20.0}, 1.0, 1.0}, 5)),
               std::invalid_argument);
}

TEST(PressureSeries, AutomaticBlocksAreAtLeastFour) {
  // tau = 30 intervals in a run of 600: no level with 4 or more blocks passes the check (it
  // needs blocks of ~230 intervals), and 2 blocks of 300 give an error from one degree of
  // freedom. The automatic choice stops at 4 blocks and says the errors have not converged;
  // two seeds may share the 4 blocks between them.
  const PressureResult one = automatic_result(600, 30.0, 5);
  EXPECT_EQ(one.blocks_per_series, 4u);
  EXPECT_FALSE(one.unconverged.empty());
  PressureEstimator two =
      estimator_of(correlated_intervals(600, 30.0, 6), PressureEstimator::automatic_blocks);
  two.append(estimator_of(correlated_intervals(600, 30.0, 7), PressureEstimator::automatic_blocks));
  EXPECT_GE(two.result().blocks_per_series, 2u);
}

TEST(PressureSeries, AutomaticBlocksEndAtTheFewestWhereDoublingSkipsThem) {
  // 3000 intervals: the doubling ladder goes from 11 blocks of 272 to 5 of 600, and 2 of 1500
  // are too few; the 4 blocks of 750 are its last rung. tau = 1000 intervals passes nowhere,
  // and the choice ends there.
  const PressureResult slow = automatic_result(3000, 1000.0, 8);
  EXPECT_EQ(slow.blocks_per_series, 4u);
  EXPECT_FALSE(slow.unconverged.empty());
  // tau = 110 intervals needs blocks of about 650 (B^3 > 2 n (2 tau)^2): the 5 of 600 fail,
  // the 4 of 750 pass.
  EXPECT_FALSE(estimator_of(correlated_intervals(3000, 110.0, 9), 5).result().unconverged.empty());
  const PressureResult chosen = automatic_result(3000, 110.0, 9);
  EXPECT_EQ(chosen.blocks_per_series, 4u);
  EXPECT_TRUE(chosen.unconverged.empty());
}

TEST(PressureSeries, AutomaticBlocksAreAsManyAsTheCorrelationTimeAllows) {
  // White intervals (tau -> 0) pass with short blocks; tau = 30 intervals needs blocks of
  // hundreds of intervals (B^3 > 2 n (2 tau)^2 with n = 20000: B > ~230), so far fewer of them.
  const PressureResult white = automatic_result(20000, 0.01, 3);
  const PressureResult slow = automatic_result(20000, 30.0, 4);
  EXPECT_TRUE(white.unconverged.empty());
  EXPECT_TRUE(slow.unconverged.empty());
  EXPECT_GT(white.blocks_per_series, 4 * slow.blocks_per_series);
  EXPECT_LE(slow.blocks_per_series, 20000u / 200u);
  // The chosen level passes, the next shorter one does not.
  const std::size_t half_length = slow.blocks.front().intervals / 2;
  const PressureResult shorter =
      estimator_of(correlated_intervals(20000, 30.0, 4), 20000 / half_length).result();
  EXPECT_FALSE(shorter.unconverged.empty());
}

}  // namespace
}  // namespace gran::analysis
