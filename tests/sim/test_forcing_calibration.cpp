// The mean-field kick, its refinement by calibration runs, and steady-state detection, on
// analytic inputs and synthetic series (the engine-driven checks are in test_forcing_engine).

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <stdexcept>
#include <vector>

#include "gran/sim/kick_calibration.hpp"
#include "gran/sim/steady_state.hpp"

namespace {

using gran::sim::calibrate_kick;
using gran::sim::CalibrationRun;
using gran::sim::effective_inelasticity;
using gran::sim::mean_field_kick;
using gran::sim::SteadyStateDetector;

/// The paper's e(u) (eq. 1) with epsilon = 0.7, beta = 3/4, v0 = 1.
double paper_restitution(double u) {
  return u < 1.0 ? 1.0 - 0.3 * std::pow(u, 0.75) : 0.7;
}

TEST(MeanFieldKick, ConstantRestitutionIsExact) {
  const auto constant = [](double) { return 0.7; };
  EXPECT_NEAR(effective_inelasticity(1.0, constant), 0.51, 1e-12);
  EXPECT_NEAR(mean_field_kick(30.0, constant), std::sqrt(0.51 * 30.0), 1e-10);
}

TEST(MeanFieldKick, PaperRestitutionMatchesPhysicsReference) {
  // docs/physics.md: (1 - e^2)_eff = 0.508 at T = 1.05 and 0.510 at T = 30, quoted to 3 decimals;
  // dv ~ 0.73 and ~ 3.9.
  EXPECT_NEAR(effective_inelasticity(1.05, paper_restitution), 0.508, 1e-3);
  EXPECT_NEAR(effective_inelasticity(30.0, paper_restitution), 0.510, 1e-3);
  EXPECT_NEAR(mean_field_kick(1.05, paper_restitution), 0.73, 0.005);
  EXPECT_NEAR(mean_field_kick(30.0, paper_restitution), 3.9, 0.05);
  // Slow collisions are nearly elastic: at low T the effective inelasticity drops.
  EXPECT_LT(effective_inelasticity(1e-3, paper_restitution), 0.2);
}

TEST(MeanFieldKick, RefusesElasticAndBadTemperatures) {
  const auto elastic = [](double) { return 1.0; };
  EXPECT_THROW(mean_field_kick(1.0, elastic), std::invalid_argument);
  EXPECT_THROW(mean_field_kick(0.0, paper_restitution), std::invalid_argument);
  EXPECT_THROW(mean_field_kick(-2.0, paper_restitution), std::invalid_argument);
}

TEST(KickCalibration, ConvergesOnAPowerLawThatIsNotTheMeanField) {
  // A synthetic gas whose steady T = 1.4 dv^2.2 (hotter than mean field, other exponent).
  int calls = 0;
  const auto measure = [&calls](double dv) {
    ++calls;
    return CalibrationRun{dv, 1.4 * std::pow(dv, 2.2), 0.0};
  };
  const double target = 30.0;
  const auto result =
      calibrate_kick(target, 0.01, mean_field_kick(target, paper_restitution), measure, 8);
  EXPECT_TRUE(result.converged);
  EXPECT_NEAR(result.temperature, target, 0.01 * target);
  // 1 % in T is 1 % / 2.2 in dv.
  const double exact = std::pow(target / 1.4, 1.0 / 2.2);
  EXPECT_NEAR(result.kick, exact, 0.01 / 2.2 * exact);
  EXPECT_LE(calls, 6);  // the T ~ dv^2 correction is off only by dv^0.2
  EXPECT_EQ(result.runs.size(), static_cast<std::size_t>(calls));
}

TEST(KickCalibration, CopesWithNoiseAndReportsTheBestRun) {
  // Measured T with 1 % Gaussian noise, tolerance 3 %: converges; with max_runs = 1 and a far
  // start it does not, and reports that run.
  std::mt19937_64 rng(5);
  std::normal_distribution<double> noise(0.0, 0.01);
  const auto measure = [&](double dv) {
    return CalibrationRun{dv, 1.2 * dv * dv * (1.0 + noise(rng)), 0.012 * dv * dv};
  };
  const auto converged = calibrate_kick(1.05, 0.03, 0.73, measure, 6);
  EXPECT_TRUE(converged.converged);
  EXPECT_NEAR(converged.temperature, 1.05, 0.03 * 1.05);
  const auto single = calibrate_kick(1.05, 0.03, 3.0, measure, 1);
  EXPECT_FALSE(single.converged);
  EXPECT_EQ(single.runs.size(), 1u);
  EXPECT_EQ(single.kick, 3.0);
  EXPECT_THROW(calibrate_kick(-1.0, 0.03, 1.0, measure, 3), std::invalid_argument);
  EXPECT_THROW(calibrate_kick(1.0, 0.0, 1.0, measure, 3), std::invalid_argument);
}

// ---------------------------------------------------------------------------------------------
// Steady state

std::vector<double> relaxing_series(std::size_t n, double tau, double amplitude, double noise,
                                    std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> gauss(0.0, noise);
  std::vector<double> series;
  for (std::size_t k = 0; k < n; ++k) {
    series.push_back(30.0 + amplitude * std::exp(-static_cast<double>(k) / tau) + gauss(rng));
  }
  return series;
}

/// The detector's verdict on the whole series.
auto steady_state_of(const std::vector<double>& series) {
  SteadyStateDetector detector;
  for (double x : series) detector.accumulate(x);
  return detector.result();
}

TEST(SteadyState, StationaryNoiseIsSteadyFromTheStart) {
  const auto state = steady_state_of(relaxing_series(400, 1.0, 0.0, 0.5, 1));
  EXPECT_TRUE(state.steady);
  EXPECT_EQ(state.first_frame, 0u);
  // Mean of 400 independent values with sd 0.5: error ~ 0.025; within 5 of them.
  EXPECT_NEAR(state.mean, 30.0, 0.125);
  EXPECT_NEAR(state.error, 0.025, 0.015);
}

TEST(SteadyState, DiscardsTheTransient) {
  // T relaxes from 50 to 30 with tau = 40 frames, noise 0.3: blocks are 50 frames, sigma_b ~
  // 0.3 / sqrt(50) = 0.042, the band 4 sigma_b ~ 0.18, which the transient 20 exp(-t / 40)
  // enters at t ~ 40 ln(20 / 0.18) ~ 190. The steady mean must then be unbiased within 0.1
  // (its error is ~ 0.3 / sqrt(800) ~ 0.01; the leftover transient < 0.18 at the start decays).
  const auto state = steady_state_of(relaxing_series(1000, 40.0, 20.0, 0.3, 2));
  ASSERT_TRUE(state.steady);
  EXPECT_GE(state.first_frame, 100u);
  EXPECT_LE(state.first_frame, 500u);
  EXPECT_NEAR(state.mean, 30.0, 0.1);
}

TEST(SteadyState, ALinearDriftIsNeverSteady) {
  SteadyStateDetector detector;
  std::mt19937_64 rng(3);
  std::normal_distribution<double> gauss(0.0, 0.3);
  for (int k = 0; k < 500; ++k) detector.accumulate(30.0 + 0.01 * k + gauss(rng));
  EXPECT_FALSE(detector.result().steady);
  detector.reset();
  EXPECT_EQ(detector.size(), 0u);
  for (int k = 0; k < 10; ++k) detector.accumulate(1.0);
  EXPECT_FALSE(detector.result().steady);  // too short to tell
  EXPECT_THROW(SteadyStateDetector(0.0), std::invalid_argument);
}

}  // namespace
