// PressureEstimator and detect_transient on synthetic interval sums with known answers.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "gran/analysis/block_average.hpp"
#include "gran/analysis/pressure.hpp"

namespace gran::analysis {
namespace {

// A gas of N = 100 disks in a 20 x 25 box (n = 0.2) at temperature T with restitution e, a
// chosen G and collision frequency omega: the sums one interval of length dt would hold.
struct Gas {
  double temperature = 2.0;
  double restitution = 0.8;
  double g = 1.2;
  double omega = 6.0;
  PressureSystem system{100, {20.0, 25.0}, 1.0, 1.0};

  [[nodiscard]] IntervalSums interval(double dt) const {
    IntervalSums s;
    s.duration = dt;
    s.thermal_energy_integral = static_cast<double>(system.particles) * temperature * dt;
    // G = m sigma sum u / (4 A t n T) = m sigma sum u / (4 * thermal energy integral).
    s.sum_approach_speed = 4.0 * s.thermal_energy_integral * g / (system.mass * system.diameter);
    s.sum_restitution_approach_speed = restitution * s.sum_approach_speed;
    // sum sigma |dp| with |dp| = m (1 + e) u / 2.
    s.sum_virial = system.diameter * system.mass * (1.0 + restitution) * s.sum_approach_speed / 2;
    s.collisions = omega * static_cast<double>(system.particles) * dt / 2.0;
    return s;
  }
};

TEST(PressureEstimator, ExactAnswersForAConsistentGas) {
  const Gas gas;
  PressureEstimator estimator(gas.system, 4);
  for (double dt : {0.5, 1.0, 0.25, 2.0, 0.75, 1.5, 0.5, 1.0, 3.0}) {
    estimator.accumulate(gas.interval(dt));
  }
  const PressureResult r = estimator.result();
  const double n = 100.0 / 500.0;
  const double z = 1.0 + (1.0 + gas.restitution) * gas.g;  // eq. 4
  // Every interval has the same ratios: the means are exact up to rounding and the block
  // spreads vanish.
  constexpr double tol = 1e-12;
  EXPECT_EQ(r.intervals, 9u);
  EXPECT_NEAR(r.duration, 10.5, tol);
  EXPECT_NEAR(r.temperature.mean, gas.temperature, tol);
  EXPECT_NEAR(r.pressure.mean, n * gas.temperature * z, tol);
  EXPECT_NEAR(r.compressibility.mean, z, tol);
  EXPECT_NEAR(r.restitution.mean, gas.restitution, tol);
  EXPECT_NEAR(r.g.mean, gas.g, tol);
  EXPECT_NEAR(r.g_approach.mean, gas.g, tol);
  EXPECT_NEAR(r.collision_frequency.mean, gas.omega, tol);
  EXPECT_NEAR(r.g_frequency.mean,
              std::sqrt(std::numbers::pi) * gas.omega / (8.0 * std::sqrt(gas.temperature)), tol);
  EXPECT_NEAR(r.collisions, gas.omega * 100.0 * 10.5 / 2.0, 1e-9);
  for (const MeanError& m : {r.temperature, r.pressure, r.compressibility, r.restitution, r.g,
                             r.g_approach, r.collision_frequency, r.g_frequency}) {
    EXPECT_EQ(m.blocks, 4u);
    EXPECT_NEAR(m.error, 0.0, 1e-12 * std::abs(m.mean));
  }
}

TEST(PressureEstimator, ElasticHardDiskReferenceGivesZ) {
  // e = 1 and G = 1.55318 must give Kolafa-Rottner's Z = 1 + 2 G = 4.10636 at any T, box, mass.
  Gas gas;
  gas.restitution = 1.0;
  gas.g = 1.55318;
  gas.temperature = 0.37;
  gas.system = PressureSystem{1000, {44.0, 40.0}, 1.0, 2.5};
  PressureEstimator estimator(gas.system, 2);
  estimator.accumulate(gas.interval(1.0));
  estimator.accumulate(gas.interval(2.0));
  const PressureResult r = estimator.result();
  EXPECT_NEAR(r.compressibility.mean, 4.10636, 1e-12);
  EXPECT_NEAR(r.g.mean, 1.55318, 1e-12);
  EXPECT_NEAR(r.g_approach.mean, 1.55318, 1e-12);
}

TEST(PressureEstimator, TemperatureIsTheTimeWeightedMean) {
  // Two intervals: T = 1 for dt = 1 and T = 3 for dt = 3. Time average (1 + 9) / 4 = 2.5, not the
  // frame average 2. The virial is set so that P = n T + 2 per interval (virial sum 4 A dt).
  Gas gas;
  PressureEstimator estimator(gas.system, 2);
  const double area = 500.0;
  for (auto [t, dt] : {std::pair{1.0, 1.0}, std::pair{3.0, 3.0}}) {
    gas.temperature = t;
    IntervalSums s = gas.interval(dt);
    s.sum_virial = 4.0 * area * dt;
    estimator.accumulate(s);
  }
  const PressureResult r = estimator.result();
  EXPECT_NEAR(r.temperature.mean, 2.5, 1e-12);
  EXPECT_NEAR(r.pressure.mean, 0.2 * 2.5 + 2.0, 1e-12);
  // Z = P / (n T) from the window totals: 1 + virial / (2 * thermal energy integral).
  EXPECT_NEAR(r.compressibility.mean, 1.0 + 4.0 * area * 4.0 / (2.0 * 100.0 * 10.0), 1e-12);
  // Two blocks with T = 1 and 3 around 2.5: sqrt(((1 - 2.5)^2 + (3 - 2.5)^2) / 2).
  EXPECT_NEAR(r.temperature.error, std::sqrt((2.25 + 0.25) / 2.0), 1e-12);
}

TEST(PressureEstimator, ErrorBarMatchesIndependentNoise) {
  // Independent Gaussian noise of width s on T per unit interval: the standard error of the
  // mean of n intervals is s / sqrt(n). With 10 blocks the estimate itself scatters by about
  // 1 / sqrt(2 * 9) = 24 %, so accept a factor 0.5 - 1.6 and a mean within 4 error bars.
  const Gas gas;
  std::mt19937_64 rng(20261212);
  std::normal_distribution<double> noise(0.0, 0.2);
  PressureEstimator estimator(gas.system, 10);
  constexpr int n = 4000;
  for (int k = 0; k < n; ++k) {
    Gas noisy = gas;
    noisy.temperature = gas.temperature + noise(rng);
    estimator.accumulate(noisy.interval(1.0));
  }
  const PressureResult r = estimator.result();
  const double expected = 0.2 / std::sqrt(static_cast<double>(n));
  EXPECT_GT(r.temperature.error, 0.5 * expected);
  EXPECT_LT(r.temperature.error, 1.6 * expected);
  EXPECT_LT(std::abs(r.temperature.mean - gas.temperature), 4.0 * r.temperature.error);
  // G, e_eff and omega per unit of thermal energy are unaffected by the noise in T.
  EXPECT_NEAR(r.g.mean, gas.g, 1e-12);
  EXPECT_NEAR(r.g.error, 0.0, 1e-12);
}

TEST(PressureEstimator, ResetAndValidation) {
  const Gas gas;
  EXPECT_THROW(PressureEstimator(gas.system, 1), std::invalid_argument);
  EXPECT_THROW(PressureEstimator(PressureSystem{0, {10.0, 10.0}, 1.0, 1.0}, 4),
               std::invalid_argument);
  EXPECT_THROW(PressureEstimator(PressureSystem{10, {0.0, 10.0}, 1.0, 1.0}, 4),
               std::invalid_argument);
  EXPECT_THROW(PressureEstimator(PressureSystem{10, {10.0, 10.0}, -1.0, 1.0}, 4),
               std::invalid_argument);
  EXPECT_THROW(PressureEstimator(PressureSystem{10, {10.0, 10.0}, 1.0, 0.0}, 4),
               std::invalid_argument);

  PressureEstimator estimator(gas.system, 3);
  IntervalSums bad = gas.interval(1.0);
  bad.duration = 0.0;
  EXPECT_THROW(estimator.accumulate(bad), std::invalid_argument);
  bad = gas.interval(1.0);
  bad.sum_virial = -1.0;
  EXPECT_THROW(estimator.accumulate(bad), std::invalid_argument);
  bad.sum_virial = std::nan("");
  EXPECT_THROW(estimator.accumulate(bad), std::invalid_argument);

  estimator.accumulate(gas.interval(1.0));
  estimator.accumulate(gas.interval(1.0));
  EXPECT_THROW((void)estimator.result(), std::invalid_argument);  // 2 intervals, 3 blocks
  estimator.accumulate(gas.interval(1.0));
  EXPECT_NO_THROW((void)estimator.result());
  estimator.reset();
  EXPECT_EQ(estimator.intervals(), 0u);

  // A block without collisions has no G.
  IntervalSums quiet = gas.interval(1.0);
  quiet.sum_approach_speed = quiet.sum_restitution_approach_speed = quiet.sum_virial = 0.0;
  quiet.collisions = 0.0;
  estimator.accumulate(gas.interval(1.0));
  estimator.accumulate(gas.interval(1.0));
  estimator.accumulate(quiet);
  EXPECT_THROW((void)estimator.result(), std::invalid_argument);
}

/// An AR(1) series x[t] = phi x[t-1] + unit Gaussian noise, started in its steady state.
std::vector<double> autoregressive(std::size_t n, double phi, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> noise(0.0, 1.0);
  std::vector<double> x(n);
  x[0] = noise(rng) / std::sqrt(1.0 - phi * phi);
  for (std::size_t t = 1; t < n; ++t) x[t] = phi * x[t - 1] + noise(rng);
  return x;
}

TEST(BlockingCheck, RejectsShortBlocksAndAcceptsLongOnesOnACorrelatedSeries) {
  // AR(1) with phi = 0.9: integrated correlation time (1 + phi) / (2 (1 - phi)) = 9.5 samples,
  // and the exact standard error of the mean of n samples 1 / ((1 - phi) sqrt(n)). Short blocks
  // underestimate it; the check must say so, and accept blocks of many correlation times. (Over
  // seeds 0-7 of this series the criterion first holds at 512 samples per block, every time.)
  constexpr std::size_t n = std::size_t{1} << 16;
  constexpr double phi = 0.9;
  const std::vector<double> x = autoregressive(n, phi, 20261216);
  const double exact = 1.0 / ((1.0 - phi) * std::sqrt(static_cast<double>(n)));
  const auto error = [&x](std::size_t length) { return block_average(x, x.size() / length).error; };
  const double base = error(1);
  for (std::size_t length = 1; length <= 64; length *= 2) {
    EXPECT_FALSE(block_error_converged(error(length), length, base, 1, n)) << length;
  }
  EXPECT_LT(error(16), 0.8 * exact);  // what the check guards against
  for (std::size_t length = 1024; length <= 4096; length *= 2) {
    EXPECT_TRUE(block_error_converged(error(length), length, base, 1, n)) << length;
  }
  // At 1024 samples per block (64 blocks) the error scatters by 1 / sqrt(2 * 63) = 9 %; accept 3
  // of those.
  EXPECT_NEAR(error(1024) / exact, 1.0, 0.27);
}

TEST(BlockingCheck, EdgeCases) {
  EXPECT_TRUE(block_error_converged(0.0, 10, 0.0, 1, 100));  // no fluctuation at all
  EXPECT_FALSE(block_error_converged(std::nan(""), 10, 1.0, 1, 100));
  EXPECT_FALSE(block_error_converged(1.0, 10, std::nan(""), 1, 100));
  EXPECT_FALSE(block_error_converged(1.0, 10, 1.0, 0, 100));  // no base level
  EXPECT_FALSE(block_error_converged(1.0, 2, 1.0, 4, 100));   // blocks shorter than the base
  EXPECT_FALSE(block_error_converged(1.0, 10, 0.0, 1, 100));  // a spread from nothing
  EXPECT_TRUE(block_error_converged(0.0, 10, 1.0, 1, 100));   // long blocks all equal
  // Uncorrelated: error_B = error_1, so B^3 > 2 n decides: B = 6 > (2 * 100)^(1/3) = 5.85.
  EXPECT_FALSE(block_error_converged(1.0, 5, 1.0, 1, 100));
  EXPECT_TRUE(block_error_converged(1.0, 6, 1.0, 1, 100));
  // A base of 2 samples per block counts lengths and samples in its units: B = 3, n = 50.
  EXPECT_FALSE(block_error_converged(1.0, 6, 1.0, 2, 100));
  EXPECT_TRUE(block_error_converged(1.0, 10, 1.0, 2, 100));
}

TEST(PressureEstimator, FlagsErrorsOfBlocksShorterThanTheCorrelationTime) {
  // T per interval follows 2 + 0.1 x with x an AR(1) series (phi = 0.99: correlation time 99.5
  // intervals). Ten blocks of 200 intervals are too short for it: T's error (and P's, through n T)
  // must be flagged, while G, e_eff and omega, exact in every interval, are not. Independent
  // noise (phi = 0) of the same length passes.
  for (const double phi : {0.99, 0.0}) {
    const Gas gas;
    const std::vector<double> x = autoregressive(2000, phi, 7);
    PressureEstimator estimator(gas.system, 10);
    for (const double xi : x) {
      Gas noisy = gas;
      noisy.temperature = gas.temperature + 0.1 * xi;
      estimator.accumulate(noisy.interval(1.0));
    }
    const PressureResult r = estimator.result();
    const auto flagged = [&r](const std::string& name) {
      return std::find(r.unconverged.begin(), r.unconverged.end(), name) != r.unconverged.end();
    };
    EXPECT_EQ(flagged("T"), phi > 0.0) << phi;
    EXPECT_EQ(flagged("P"), phi > 0.0) << phi;
    EXPECT_EQ(flagged("G_omega"), phi > 0.0) << phi;  // omega is fixed, sqrt(T) is not
    for (const char* exact : {"G", "G_u", "e_eff", "omega", "Z"}) {
      EXPECT_FALSE(flagged(exact)) << exact << ' ' << phi;
    }
    // The blocking table: lengths 1, 2, ..., 512 (3 blocks; 1024 would leave only one).
    ASSERT_EQ(r.blocking.size(), 10u);
    EXPECT_EQ(r.blocking.front().length, 1u);
    EXPECT_EQ(r.blocking.back().length, 512u);
    EXPECT_EQ(r.blocking.back().blocks, 3u);
    EXPECT_NEAR(r.blocking[3].duration, 8.0, 1e-12);
    // Blocks of one interval: T's error is 0.1 times the plain standard error of the x.
    EXPECT_NEAR(r.blocking.front().temperature_error, 0.1 * block_average(x, x.size()).error, 1e-9);
  }
}

// Temperature series T(t) = T0 (1 + amplitude exp(-t / tau)) + noise, unit intervals.
struct Series {
  std::vector<double> energy;
  std::vector<double> duration;
};

Series relaxing(std::size_t n, double amplitude, double tau, double noise_width,
                std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> noise(0.0, noise_width);
  Series s;
  for (std::size_t k = 0; k < n; ++k) {
    const double t = static_cast<double>(k) + 0.5;
    s.energy.push_back(1.0 + amplitude * std::exp(-t / tau) + noise(rng));
    s.duration.push_back(1.0);
  }
  return s;
}

TEST(DetectTransient, SteadySeriesKeepsEverything) {
  // Pure noise: with threshold 4 the false-drift probability is about 0.4 % per start (t
  // distribution, 8 degrees of freedom); this fixed seed is one such draw.
  const Series s = relaxing(1000, 0.0, 1.0, 0.05, 7);
  const TransientDetection d = detect_transient(s.energy, s.duration);
  EXPECT_EQ(d.first_interval, 0u);
  EXPECT_EQ(d.candidates_tested, 1u);
  EXPECT_LE(d.drift_statistic, 4.0);
}

TEST(DetectTransient, ConstantSeriesKeepsEverything) {
  const std::vector<double> energy(100, 3.0);
  const std::vector<double> duration(100, 0.5);
  EXPECT_EQ(detect_transient(energy, duration).first_interval, 0u);
}

TEST(DetectTransient, SkipsAnExponentialTransient) {
  // Amplitude 1 decaying with tau = 40 intervals, noise 0.01 per interval: a 100-interval block
  // has a standard error of 0.001, so the transient is visible until its mean over the first
  // block drops to a few 1e-3, i.e. a start of 150-300 intervals. The chosen start must leave
  // a residual transient below 3 % at the start and keep at least half of the run.
  const Series s = relaxing(2000, 1.0, 40.0, 0.01, 11);
  const TransientDetection d = detect_transient(s.energy, s.duration);
  EXPECT_GE(d.first_interval, 100u);  // exp(-100/40) = 8 %: would still show in the first block
  EXPECT_LE(d.first_interval, 1000u);
  EXPECT_LT(std::exp(-static_cast<double>(d.first_interval) / 40.0), 0.03);
  EXPECT_EQ(d.first_interval % 100, 0u);  // candidates are multiples of 1/20 of the series
}

TEST(DetectTransient, SlowRiseIsATrendNotASteadyState) {
  // T rises linearly by A = 0.08 over the first half of 2000 unit intervals, then stays (the
  // shape of the largest box's shear-flow build-up). With noise 0.1 per interval a
  // 100-interval block has a spread of 0.01 = A / 8. The first-block test alone is noisy (one
  // block against 19) and accepts early starts, leaving most of the rise in the window; the
  // slope of the 20 block means there is several of its standard errors. So with the trend
  // test the start must never come earlier, must come later in most draws (where the
  // first-block test passed a start inside the rise), and must leave at most 0.7 A of it.
  int later = 0;
  for (std::uint64_t seed : {5u, 6u, 7u, 8u, 9u, 10u}) {
    std::mt19937_64 rng(seed);
    std::normal_distribution<double> noise(0.0, 0.1);
    std::vector<double> energy;
    std::vector<double> duration(2000, 1.0);
    for (int k = 0; k < 2000; ++k) {
      energy.push_back(1.0 + 0.08 * std::min(1.0, (k + 0.5) / 1000.0) + noise(rng));
    }
    const TransientDetection alone =
        detect_transient(energy, duration, 4.0, std::numeric_limits<double>::infinity());
    const TransientDetection d = detect_transient(energy, duration);
    EXPECT_GE(d.first_interval, alone.first_interval) << "seed " << seed;
    EXPECT_GE(d.first_interval, 300u) << "seed " << seed;
    EXPECT_LE(d.trend_statistic, 4.0);
    later += d.first_interval > alone.first_interval ? 1 : 0;
  }
  EXPECT_GE(later, 3);
}

TEST(DetectTransient, CoolingGasHasNoSteadyState) {
  // Haff-like cooling T = 1 / (1 + t / 50)^2 never settles.
  std::vector<double> energy;
  std::vector<double> duration(400, 1.0);
  for (int k = 0; k < 400; ++k) energy.push_back(1.0 / std::pow(1.0 + (k + 0.5) / 50.0, 2));
  EXPECT_THROW((void)detect_transient(energy, duration), std::runtime_error);
}

TEST(DetectTransient, TooShortSeriesIsRefused) {
  const std::vector<double> energy(19, 1.0);
  const std::vector<double> duration(19, 1.0);
  try {
    (void)detect_transient(energy, duration);
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("--skip"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace gran::analysis
