// Velocity correlation kernels on synthetic frames with known answers.

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "corr_test_support.hpp"
#include "gran/analysis/velocity_correlation.hpp"

namespace gran::analysis {
namespace {

using test::brute_force;
using test::random_positions;

VelocityCorrelationConfig params(double dr, double r_max, CorrelationMethod method,
                                 bool lab_frame = false) {
  VelocityCorrelationConfig p;
  p.dr = dr;
  p.r_max = r_max;
  p.method = method;
  p.lab_frame = lab_frame;
  p.exact_up_to = 0.0;  // automatic always splits: exact below 6 sigma, fft beyond
  return p;
}

// Uniform flow in the lab frame: every pair has par = (U.k)^2 and perp = (U.p)^2, so
// par + perp = |U|^2 exactly in every bin, and each bin equals the brute-force sum (to
// rounding). Relative to the mean velocity the same flow is zero everywhere.
TEST(CorrKernel, UniformFlowIsExact) {
  std::mt19937_64 rng(1);
  formats::Frame frame = random_positions(600, 20.0, rng);
  const Eigen::Vector2d u{1.5, -0.5};
  frame.velocity.assign(frame.size(), u);
  const CorrelationSums reference = brute_force(frame, 0.5, 10.0);
  for (auto method : {CorrelationMethod::exact, CorrelationMethod::automatic}) {
    VelocityCorrelation lab(params(0.5, 10.0, method, true));
    lab.accumulate(frame);
    const auto par = lab.par();
    const auto perp = lab.perp();
    const auto totals = lab.totals();
    ASSERT_EQ(lab.bins(), 20u);
    for (std::size_t b = 0; b < lab.bins(); ++b) {
      if (totals.pairs[b] == 0) continue;
      EXPECT_NEAR(par[b] + perp[b], u.squaredNorm(), 1e-12) << "bin " << b;
      if (method == CorrelationMethod::exact || lab.bin_upper(b) <= 6.0) {
        EXPECT_EQ(totals.pairs[b], reference.pairs[b]) << "bin " << b;
        EXPECT_NEAR(totals.par[b], reference.par[b], 1e-9 * reference.pairs[b]) << "bin " << b;
        EXPECT_NEAR(totals.perp[b], reference.perp[b], 1e-9 * reference.pairs[b]) << "bin " << b;
      }
    }
    VelocityCorrelation relative(params(0.5, 10.0, method, false));
    relative.accumulate(frame);
    for (std::size_t b = 0; b < relative.bins(); ++b) {
      if (totals.pairs[b] == 0) continue;
      EXPECT_NEAR(relative.par()[b], 0.0, 1e-12);
      EXPECT_NEAR(relative.perp()[b], 0.0, 1e-12);
    }
    EXPECT_NEAR(relative.temperatures().front(), 0.0, 1e-24);
  }
}

// The cell lists against the brute-force sum for random velocities, from a small r_max (many
// cells) to r_max = L/2 (two cells per axis, where neighbour offsets must not repeat), in a
// non-square box.
TEST(CorrKernel, ExactMatchesBruteForce) {
  std::mt19937_64 rng(2);
  std::normal_distribution<double> g(0.0, 1.0);
  formats::Frame frame = random_positions(400, 16.0, rng);
  frame.box = {16.0, 12.0};
  for (auto& x : frame.position) x.y() *= 12.0 / 16.0;
  for (auto& v : frame.velocity) v = {g(rng), g(rng)};
  for (double r_max : {1.3, 3.9, 5.5, 6.0}) {
    const CorrelationSums ref = brute_force(frame, 0.3, r_max);
    const CorrelationSums got = correlation_sums_exact(frame, frame.velocity, 0.3, r_max);
    ASSERT_EQ(got.bins(), ref.bins());
    for (std::size_t b = 0; b < ref.bins(); ++b) {
      EXPECT_EQ(got.pairs[b], ref.pairs[b]) << "r_max " << r_max << " bin " << b;
      EXPECT_NEAR(got.par[b], ref.par[b], 1e-10) << "r_max " << r_max << " bin " << b;
      EXPECT_NEAR(got.perp[b], ref.perp[b], 1e-10) << "r_max " << r_max << " bin " << b;
    }
  }
}

// Hand-checked pairs across the periodic edges of a 10 x 10 box (lab frame, dr = 0.1,
// r_max = 1.5; the three pairs are farther than r_max from each other):
//  A (0.5, 5) v (1, 0) and B (9.5, 5) v (2, 1): d = (-1, 0), r = 1, par = (-1)(-2) = 2,
//    p = (0, -1), perp = 0 * (-1) = 0.
//  C (3, 0.2) v (1, 1) and D (3, 9.7) v (1, -1): d = (0, -0.5), k = (0, -1), par = (-1)(1) = -1,
//    p = (1, 0), perp = 1 * 1 = 1.
//  E (0.1, 0.1) v (1, 0) and F (9.9, 9.9) v (0, 1): d = (-0.2, -0.2), r = 0.2828,
//    k = -(1, 1)/sqrt2, par = 1/2, p = (1, -1)/sqrt2, perp = (1/sqrt2)(-1/sqrt2) = -1/2.
// All coordinates are on the 0.05 grid, so the FFT method places these pairs exactly too.
TEST(CorrKernel, HandCheckedPairsAcrossPeriodicEdges) {
  formats::Frame frame;
  frame.box = {10.0, 10.0};
  frame.position = {{0.5, 5.0}, {9.5, 5.0}, {3.0, 0.2}, {3.0, 9.7}, {0.1, 0.1}, {9.9, 9.9}};
  frame.velocity = {{1, 0}, {2, 1}, {1, 1}, {1, -1}, {1, 0}, {0, 1}};
  const CorrelationSums exact = correlation_sums_exact(frame, frame.velocity, 0.1, 1.5);
  const CorrelationSums fft = correlation_sums_fft(frame, frame.velocity, 0.1, 1.5, 0.0, 0.05);
  for (const CorrelationSums* s : {&exact, &fft}) {
    const bool is_fft = s == &fft;
    double total_pairs = 0.0;
    for (double c : s->pairs) total_pairs += c;
    EXPECT_NEAR(total_pairs, 3.0, 1e-9) << (is_fft ? "fft" : "exact");
    EXPECT_NEAR(s->pairs[10], 1.0, 1e-9);
    EXPECT_NEAR(s->par[10], 2.0, 1e-9);
    EXPECT_NEAR(s->perp[10], 0.0, 1e-9);
    EXPECT_NEAR(s->pairs[5], 1.0, 1e-9);
    EXPECT_NEAR(s->par[5], -1.0, 1e-9);
    EXPECT_NEAR(s->perp[5], 1.0, 1e-9);
    EXPECT_NEAR(s->pairs[2], 1.0, 1e-9);
    EXPECT_NEAR(s->par[2], 0.5, 1e-9);
    EXPECT_NEAR(s->perp[2], -0.5, 1e-9);
  }
}

// Independent Gaussian velocities (T = 1): both functions vanish. For independent velocities
// the pair products in a bin are uncorrelated with unit variance, so the bin mean has standard
// error 1/sqrt(N_r) (N_r summed over frames); subtracting the mean velocity adds a bias of
// order -T/N. Tolerance: 5/sqrt(N_r) + 2/N per bin (a 5-sigma band; the seed is fixed).
TEST(CorrKernel, IndependentVelocitiesGiveZero) {
  std::mt19937_64 rng(3);
  std::normal_distribution<double> g(0.0, 1.0);
  const std::size_t n = 1500;
  for (auto method : {CorrelationMethod::exact, CorrelationMethod::fft}) {
    VelocityCorrelation corr(params(1.0, 20.0, method));
    for (int f = 0; f < 6; ++f) {
      formats::Frame frame = random_positions(n, 40.0, rng);
      for (auto& v : frame.velocity) v = {g(rng), g(rng)};
      corr.accumulate(frame);
    }
    const auto totals = corr.totals();
    const auto par = corr.par();
    const auto perp = corr.perp();
    for (std::size_t b = 1; b < corr.bins(); ++b) {
      const double tol = 5.0 / std::sqrt(totals.pairs[b]) + 2.0 / static_cast<double>(n);
      EXPECT_NEAR(par[b], 0.0, tol) << to_string(method) << " bin " << b;
      EXPECT_NEAR(perp[b], 0.0, tol) << to_string(method) << " bin " << b;
    }
    // Per frame T is the mean of N values |v|^2/2 ~ Exp(1): standard deviation 1/sqrt(N).
    for (double t : corr.temperatures()) EXPECT_NEAR(t, 1.0, 5.0 / std::sqrt(double(n)));
  }
}

// Transverse shear wave v_x = A sin(2 pi y / L), v_y = 0. Averaging over the position of
// particle 1 and the pair direction phi (uniform on the circle for r < L/2):
//   <v1x v2x> = (A^2/2) cos(q r sin phi), q = 2 pi / L,
//   par  = (A^2/2) <cos^2 phi cos(q r sin phi)> = (A^2/4) (J0(qr) + J2(qr)),
//   perp = (A^2/2) <sin^2 phi cos(q r sin phi)> = (A^2/4) (J0(qr) - J2(qr)).
// Random positions make each bin a sample average; the tolerance is 5 standard errors from the
// frame-to-frame spread (independent positions per frame) plus 2e-3 A^2 for the bin-centre
// evaluation and the mean-velocity subtraction (order A^2 / N).
TEST(CorrKernel, ShearWaveMatchesBesselFunctions) {
  std::mt19937_64 rng(4);
  const double box = 50.0;
  const double amplitude = 2.0;
  const double q = 2.0 * M_PI / box;
  const int frames = 8;
  for (auto method : {CorrelationMethod::automatic, CorrelationMethod::exact}) {
    VelocityCorrelation corr(params(0.5, 25.0, method));
    for (int f = 0; f < frames; ++f) {
      formats::Frame frame = random_positions(3000, box, rng);
      for (std::size_t i = 0; i < frame.size(); ++i) {
        frame.velocity[i] = {amplitude * std::sin(q * frame.position[i].y()), 0.0};
      }
      corr.accumulate(frame);
    }
    const auto par = corr.par();
    const auto perp = corr.perp();
    for (std::size_t b = 2; b < corr.bins(); ++b) {
      const double r = 0.5 * (corr.bin_lower(b) + corr.bin_upper(b));
      const double j0 = std::cyl_bessel_j(0.0, q * r);
      const double j2 = std::cyl_bessel_j(2.0, q * r);
      double s2_par = 0.0;
      double s2_perp = 0.0;
      for (const auto& fs : corr.per_frame()) {
        s2_par += std::pow(fs.par[b] / fs.pairs[b] - par[b], 2);
        s2_perp += std::pow(fs.perp[b] / fs.pairs[b] - perp[b], 2);
      }
      const double se_par = std::sqrt(s2_par / (frames * (frames - 1.0)));
      const double se_perp = std::sqrt(s2_perp / (frames * (frames - 1.0)));
      const double a2 = amplitude * amplitude;
      EXPECT_NEAR(par[b], a2 / 4 * (j0 + j2), 5 * se_par + 2e-3 * a2)
          << to_string(method) << " r " << r;
      EXPECT_NEAR(perp[b], a2 / 4 * (j0 - j2), 5 * se_perp + 2e-3 * a2)
          << to_string(method) << " r " << r;
    }
  }
}

TEST(CorrKernel, RejectsBadParametersAndFrames) {
  EXPECT_THROW(VelocityCorrelation(params(0.0, 5.0, CorrelationMethod::exact)),
               std::invalid_argument);
  EXPECT_THROW(VelocityCorrelation(params(0.1, -1.0, CorrelationMethod::exact)),
               std::invalid_argument);
  try {
    VelocityCorrelation corr(params(0.1, 6.0, CorrelationMethod::exact));
    std::mt19937_64 rng(5);
    corr.accumulate(random_positions(10, 10.0, rng));
    FAIL() << "r_max > L/2 accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("--rmax"), std::string::npos) << e.what();
  }
  VelocityCorrelation corr(params(0.1, 2.0, CorrelationMethod::exact));
  std::mt19937_64 rng(6);
  formats::Frame no_velocity = random_positions(10, 10.0, rng);
  no_velocity.velocity.clear();
  EXPECT_THROW(corr.accumulate(no_velocity), std::invalid_argument);
  EXPECT_THROW(parse_correlation_method("direct"), std::invalid_argument);
  EXPECT_EQ(parse_correlation_method("fft"), CorrelationMethod::fft);
}

}  // namespace
}  // namespace gran::analysis
