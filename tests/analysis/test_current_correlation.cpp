// CurrentCorrelation on synthetic frames: the wave vectors it picks, its Fourier sums against
// a brute-force sum, a decaying transverse shear wave (the viscosity comes back), independent
// velocities (no correlation at t > 0 within the errors), seeds appended as series, and the
// refusals.

#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include "gran/analysis/centre_of_mass.hpp"
#include "gran/analysis/current_correlation.hpp"

namespace gran::analysis {
namespace {

constexpr double two_pi = 2.0 * std::numbers::pi;

std::vector<Eigen::Vector2d> random_positions(std::size_t n, double box, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(0.0, box);
  std::vector<Eigen::Vector2d> out;
  for (std::size_t i = 0; i < n; ++i) out.emplace_back(u(rng), u(rng));
  return out;
}

std::vector<Eigen::Vector2d> gaussian_velocities(std::size_t n, double sd, std::mt19937_64& rng) {
  std::normal_distribution<double> g(0.0, sd);
  std::vector<Eigen::Vector2d> out;
  for (std::size_t i = 0; i < n; ++i) out.emplace_back(g(rng), g(rng));
  return out;
}

TEST(CurrentWaveVectors, WholeShellsOfTheSmallestVectors) {
  CurrentCorrelationConfig config;  // 20 vectors: shells |n|^2 = 1, 2, 4, 5, 8, 9, 10, 13
  const WaveVectorShells shells = current_wave_vectors({30.0, 30.0}, config);
  const std::vector<std::size_t> expected_sizes = {2, 2, 2, 4, 2, 2, 4, 4};
  ASSERT_EQ(shells.shells(), expected_sizes.size());
  for (std::size_t s = 0; s < shells.shells(); ++s) {
    EXPECT_EQ(shells.shell_begin[s + 1] - shells.shell_begin[s], expected_sizes[s]) << s;
  }
  EXPECT_NEAR(shells.vectors.front().k, two_pi / 30.0, 1e-14);
  EXPECT_NEAR(shells.vectors.back().k, std::sqrt(13.0) * two_pi / 30.0, 1e-13);
  for (const WaveVector& w : shells.vectors) {
    EXPECT_TRUE(w.ny > 0 || (w.ny == 0 && w.nx > 0)) << w.nx << " " << w.ny;  // half plane
  }
  config.k_max = std::sqrt(2.0) * two_pi / 30.0;  // inclusive: |n| = 1 and sqrt 2
  EXPECT_EQ(current_wave_vectors({30.0, 30.0}, config).vectors.size(), 4u);
  // A rectangular box: the shorter wave number along the longer edge comes first.
  config.k_max.reset();
  config.wave_vectors = 1;
  const WaveVectorShells rect = current_wave_vectors({40.0, 20.0}, config);
  ASSERT_EQ(rect.vectors.size(), 1u);
  EXPECT_EQ(rect.vectors[0].nx, 1);
  EXPECT_EQ(rect.vectors[0].ny, 0);
}

TEST(CurrentWaveVectors, RefusesBadSelections) {
  CurrentCorrelationConfig config;
  config.wave_vectors = 0;
  EXPECT_THROW(
      {
        try {
          CurrentCorrelation c(config);
        } catch (const std::invalid_argument& e) {
          EXPECT_NE(std::string(e.what()).find("--wave-vectors"), std::string::npos);
          throw;
        }
      },
      std::invalid_argument);
  config.wave_vectors = max_wave_vectors + 1;
  EXPECT_THROW(CurrentCorrelation{config}, std::invalid_argument);
  config.wave_vectors = 20;
  config.k_max = 0.1;  // below 2 pi / 30
  try {
    (void)current_wave_vectors({30.0, 30.0}, config);
    ADD_FAILURE() << "a kmax below the smallest wave number was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("--kmax: 0.1 is below"), std::string::npos) << e.what();
  }
  config.k_max = 50.0;
  EXPECT_THROW((void)current_wave_vectors({30.0, 30.0}, config), std::invalid_argument);
  config.k_max.reset();
  config.max_lag = -1.0;
  EXPECT_THROW(CurrentCorrelation{config}, std::invalid_argument);
  config.max_lag.reset();
  config.fit_until = 0.0;
  EXPECT_THROW(CurrentCorrelation{config}, std::invalid_argument);
}

// The recurrences and the projections against exp(i k.r) evaluated directly for every
// particle and wave vector (agreement to 1e-10 relative of the sums' scale, sqrt(N) v).
TEST(CurrentSample, MatchesABruteForceSum) {
  std::mt19937_64 rng(5);
  const Eigen::Vector2d box(23.0, 17.0);
  const auto r = random_positions(300, 23.0, rng);
  const auto v = gaussian_velocities(300, 1.0, rng);
  CurrentCorrelationConfig config;
  config.wave_vectors = 30;
  const WaveVectorShells shells = current_wave_vectors(box, config);
  const CurrentSample sample =
      current_sample(box, shells.vectors, r, v, true, Eigen::Vector2d::Zero());
  for (std::size_t w = 0; w < shells.vectors.size(); ++w) {
    const WaveVector& k = shells.vectors[w];
    std::complex<double> jx, jy;
    for (std::size_t i = 0; i < r.size(); ++i) {
      const std::complex<double> e = std::polar(1.0, k.kx * r[i].x() + k.ky * r[i].y());
      jx += v[i].x() * e;
      jy += v[i].y() * e;
    }
    const std::complex<double> par = (k.kx * jx + k.ky * jy) / k.k;
    const std::complex<double> perp = (-k.ky * jx + k.kx * jy) / k.k;
    EXPECT_LT(std::abs(sample.par[w] - par), 1e-10 * std::sqrt(300.0)) << w;
    EXPECT_LT(std::abs(sample.perp[w] - perp), 1e-10 * std::sqrt(300.0)) << w;
  }
}

// A transverse shear wave v_x(y, t) = A exp(-nu k^2 t) sin(k y), k = 2 pi / L, on fixed
// random positions, plus independent Gaussian noise of sd 0.05 per component in every frame.
// The normalised C_perp of the first shell is then exp(-nu k^2 t) up to the noise: its share of
// C_perp(k, 0) is T / (N A^2 e^{-2 Gamma t0} / 8) < 1e-3 over the run, and its cross terms
// with the wave average to zero over the origins. So nu comes back within 1 %.
TEST(CurrentCorrelation, RecoversTheViscosityOfADecayingShearWave) {
  std::mt19937_64 rng(11);
  const double box = 40.0;
  const std::size_t n = 2000;
  const double nu = 2.0;
  const double k = two_pi / box;
  const double dt = 0.5;
  const auto positions = random_positions(n, box, rng);
  CurrentCorrelationConfig config;
  config.max_lag = 10.0;  // exp(-nu k^2 10) = 0.61: the whole window is fitted
  CurrentCorrelation cc(config);
  for (int f = 0; f < 80; ++f) {
    const double t = f * dt;
    auto velocities = gaussian_velocities(n, 0.05, rng);
    for (std::size_t i = 0; i < n; ++i) {
      velocities[i].x() += std::exp(-nu * k * k * t) * std::sin(k * positions[i].y());
    }
    cc.accumulate({box, box}, positions, velocities, t);
  }
  const CurrentCorrelationResult r = cc.result(10);
  EXPECT_EQ(r.lag_frames, 20u);
  EXPECT_EQ(r.origins, 60u);
  EXPECT_NEAR(r.k[0], k, 1e-14);
  EXPECT_EQ(r.fit[0].stop, FitStop::max_lag);
  EXPECT_EQ(r.fit[0].lags, 20u);
  EXPECT_NEAR(r.nu[0].mean, nu, 0.01 * nu);
  EXPECT_NEAR(r.eta[0].mean, nu * static_cast<double>(n) / (box * box), 0.01 * nu);
  EXPECT_LT(r.nu[0].error, 0.01 * nu);
  // The normalised correlation itself, lag by lag.
  for (std::size_t l = 0; l <= r.lag_frames; ++l) {
    EXPECT_NEAR(r.c_perp_norm[0][l].mean, std::exp(-nu * k * k * r.lag_time[l]), 2e-3) << l;
  }
  // The wave is transverse: C_par is only what the wave sampled at random positions leaks
  // into k = (2 pi / L, 0), of order A^2 / 4, far below C_perp's N A^2 / 8.
  EXPECT_LT(r.c_par[0][0].mean, 0.01 * r.c_perp[0][0].mean);
}

// The shear wave of the test above in a gas that drifts at V = (0.7, -0.4): positions wrapped
// into the box with their image counters, velocities plus V. The correlations follow the centre
// of mass, so they equal those of the gas at rest to rounding. Without following it the phases
// turn by k . V t, which at the largest lag (k V_y t = 0.63) is far outside that tolerance.
TEST(CurrentCorrelation, FollowsADriftingCentreOfMass) {
  std::mt19937_64 rng(11);
  const double box = 40.0;
  const std::size_t n = 2000;
  const double k = two_pi / box;
  const Eigen::Vector2d drift(0.7, -0.4);
  const auto positions = random_positions(n, box, rng);
  CurrentCorrelationConfig config;
  config.max_lag = 10.0;
  CurrentCorrelation rest(config), drifting(config);
  for (int f = 0; f < 80; ++f) {
    const double t = f * 0.5;
    auto velocities = gaussian_velocities(n, 0.05, rng);
    std::vector<Eigen::Vector2d> moved(n), moving(n);
    std::vector<Eigen::Vector2i> image(n);
    for (std::size_t i = 0; i < n; ++i) {
      velocities[i].x() += std::exp(-0.04 * t) * std::sin(k * positions[i].y());
      const Eigen::Vector2d unwrapped = positions[i] + drift * t;
      image[i] = (unwrapped / box).array().floor().cast<int>();
      moved[i] = unwrapped - image[i].cast<double>() * box;
      moving[i] = velocities[i] + drift;
    }
    rest.accumulate({box, box}, positions, velocities, t);
    drifting.accumulate({box, box}, moved, moving, t, centre_of_mass({box, box}, moved, image));
  }
  const CurrentCorrelationResult a = rest.result(10);
  const CurrentCorrelationResult b = drifting.result(10);
  ASSERT_EQ(a.k.size(), b.k.size());
  for (std::size_t s = 0; s < a.k.size(); ++s) {
    for (std::size_t l = 0; l <= a.lag_frames; ++l) {
      const double scale = std::abs(a.c_perp[s][0].mean) + std::abs(a.c_par[s][0].mean);
      EXPECT_NEAR(b.c_perp[s][l].mean, a.c_perp[s][l].mean, 1e-9 * scale) << s << " " << l;
      EXPECT_NEAR(b.c_par[s][l].mean, a.c_par[s][l].mean, 1e-9 * scale) << s << " " << l;
    }
  }
  EXPECT_NEAR(b.nu[0].mean, a.nu[0].mean, 1e-9 * a.nu[0].mean);
}

// A frame read from a file holds wrapped positions: without image counters the centre of mass
// of a drifting gas cannot be followed, and the frame is refused unless lab-frame; a gas at
// rest (zero mean velocity) does not drift and is accepted.
TEST(CurrentCorrelation, RefusesAFileFrameOfADriftingGasWithoutImageCounters) {
  std::mt19937_64 rng(3);
  formats::Frame frame;
  frame.box = {10.0, 10.0};
  frame.position = random_positions(50, 10.0, rng);
  frame.velocity = gaussian_velocities(50, 1.0, rng);
  Eigen::Vector2d mean = Eigen::Vector2d::Zero();
  for (const auto& v : frame.velocity) mean += v / 50.0;
  formats::Frame at_rest = frame;
  for (auto& v : at_rest.velocity) v -= mean;
  CurrentCorrelation resting(CurrentCorrelationConfig{});
  EXPECT_NO_THROW(resting.accumulate(at_rest));
  CurrentCorrelation cc(CurrentCorrelationConfig{});
  try {
    cc.accumulate(frame);
    FAIL() << "accepted a frame without image counters";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("image counters"), std::string::npos) << e.what();
  }
  CurrentCorrelationConfig lab;
  lab.lab_frame = true;
  CurrentCorrelation lab_frame(lab);
  EXPECT_NO_THROW(lab_frame.accumulate(frame));
}

// Independent Gaussian velocities (T = 1) in every frame, fresh random positions: C(k, t > 0)
// vanishes. Each of the 8 shells x 5 lags x 2 components must lie within 4.5 of its block
// errors (t-distributed with 9 degrees of freedom for 10 blocks: a chance of about 1e-3 per
// value, so about 8 % for any of 80 - but the seed is fixed, and the mean-square check below
// is the sharper one); the mean of (C / error)^2 over them is that of a t_9 variable, 9/7,
// with a spread of about 0.3 for 80 independent values, so it must lie in [0.6, 2.2]:
// errors off by a factor 1.4 either way fail. C(k, 0) is T (1 - 1/N) within 4 errors.
TEST(CurrentCorrelation, IndependentVelocitiesAreUncorrelatedInTime) {
  std::mt19937_64 rng(23);
  const double box = 25.0;
  const std::size_t n = 500;
  CurrentCorrelationConfig config;
  config.max_lag = 5.0;
  CurrentCorrelation cc(config);
  for (int f = 0; f < 400; ++f) {
    cc.accumulate({box, box}, random_positions(n, box, rng), gaussian_velocities(n, 1.0, rng), f);
  }
  const CurrentCorrelationResult r = cc.result(10);
  ASSERT_EQ(r.k.size(), 8u);
  double sum_sq = 0.0;
  int count = 0;
  for (std::size_t s = 0; s < r.k.size(); ++s) {
    for (const auto* c : {&r.c_perp[s], &r.c_par[s]}) {
      EXPECT_NEAR((*c)[0].mean, 1.0 - 1.0 / static_cast<double>(n), 4.0 * (*c)[0].error) << s;
      for (std::size_t l = 1; l <= r.lag_frames; ++l) {
        const double z = (*c)[l].mean / (*c)[l].error;
        EXPECT_LT(std::abs(z), 4.5) << "shell " << s << " lag " << l;
        sum_sq += z * z;
        ++count;
      }
    }
  }
  EXPECT_EQ(count, 80);
  EXPECT_GT(sum_sq / count, 0.6);
  EXPECT_LT(sum_sq / count, 2.2);
}

// append() keeps each seed a series: lag pairs never straddle two seeds, and the origins are
// the first n - L frames of each.
TEST(CurrentCorrelation, AppendedSeedsAreSeparateSeries) {
  std::mt19937_64 rng(3);
  CurrentCorrelationConfig config;
  config.wave_vectors = 2;
  config.max_lag = 2.0;
  CurrentCorrelation a(config), b(config), whole(config);
  const auto positions = random_positions(100, 12.0, rng);
  for (int f = 0; f < 12; ++f) {
    const auto v = gaussian_velocities(100, 1.0, rng);
    (f < 6 ? a : b).accumulate({12.0, 12.0}, positions, v, (f % 6) * 1.0);
    whole.accumulate({12.0, 12.0}, positions, v, f * 1.0);
  }
  a.append(b);
  EXPECT_EQ(a.series(), (std::vector<std::size_t>{6, 6}));
  const CurrentCorrelationResult r = a.result(2);
  EXPECT_EQ(r.origins, 8u);  // 4 per seed
  EXPECT_EQ(whole.result(2).origins, 10u);
  // By hand: lag 1 of shell 0 over the origins 0..3 and 6..9.
  double sum = 0.0;
  const auto& frames = a.per_frame();
  for (std::size_t o : {0u, 1u, 2u, 3u, 6u, 7u, 8u, 9u}) {
    for (std::size_t w = 0; w < 2; ++w) {
      sum += (frames[o + 1].perp[w] * std::conj(frames[o].perp[w])).real();
    }
  }
  EXPECT_NEAR(r.c_perp[0][1].mean, sum / (8.0 * 2.0 * 100.0), 1e-12);
  CurrentCorrelation other_box(config);
  other_box.accumulate({13.0, 13.0}, positions, gaussian_velocities(100, 1.0, rng), 0.0);
  EXPECT_THROW(a.append(other_box), std::invalid_argument);
}

TEST(CurrentCorrelation, RefusesUnequalSpacingAndLongLags) {
  std::mt19937_64 rng(7);
  CurrentCorrelationConfig config;
  config.max_lag = 3.0;
  CurrentCorrelation cc(config);
  const auto positions = random_positions(50, 10.0, rng);
  for (double t : {0.0, 1.0, 2.0, 3.5}) {
    cc.accumulate({10.0, 10.0}, positions, gaussian_velocities(50, 1.0, rng), t);
  }
  try {
    (void)cc.result(2);
    ADD_FAILURE() << "unequal spacing accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("time: expected equally spaced frames"), std::string::npos)
        << e.what();
  }
  CurrentCorrelation three(config);
  for (double t : {0.0, 1.0, 2.0}) {
    three.accumulate({10.0, 10.0}, positions, gaussian_velocities(50, 1.0, rng), t);
  }
  try {
    (void)three.result(2);
    ADD_FAILURE() << "a lag beyond the frames accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("--max-lag: 3 sigma/v0 is 3 frame intervals"),
              std::string::npos)
        << e.what();
  }
  EXPECT_THROW(three.accumulate({11.0, 10.0}, positions, gaussian_velocities(50, 1.0, rng), 3.0),
               std::invalid_argument);
}

}  // namespace
}  // namespace gran::analysis
