// The FFT method against the exact pair method on the same frames. Both sum the same pair
// products; the FFT places each pair at its grid offset instead of its true separation (off by
// less than sqrt(2) h in distance, by about h / r in direction), so for correlations that are
// smooth on the scale of h the two agree closely beyond a few sigma.
//
// The frames: 4 frames of N = 3969 uniformly random positions in L = 70 sigma, velocities = a
// random smooth field (Fourier modes |n| <= 5 with random amplitudes, correlations of range
// ~ L / 5 and of both signs, up to ~0.8 T) + independent thermal noise.
//
// What differs: a pair near a bin edge lands in the neighbouring bin, so each bin averages a
// slightly different sample of pairs. That difference is a zero-mean resampling noise which
// shrinks with the number of frames and grows with h / dr, plus a systematic smoothing of order
// h^2 C''(r), negligible here. Tolerance (stated in velocity_correlation.hpp too): with the
// default grid spacing min(dr/2, 0.25 sigma), the 4-frame average of every bin at r >= 6 sigma
// (the FFT part of the automatic method) agrees within 1e-2 T of the exact result (about 1.3 %
// of the largest correlation), for dr = 0.25, 0.5 and 1. The measured worst case is printed
// (about half the tolerance at dr = 0.25 and 0.5).

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>

#include "corr_test_support.hpp"
#include "gran/analysis/velocity_correlation.hpp"

namespace gran::analysis {
namespace {

formats::Frame correlated_frame(unsigned seed, std::size_t side, double box) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> g(0.0, 1.0);
  std::uniform_real_distribution<double> uniform(0.0, box);
  formats::Frame frame;
  frame.box = {box, box};
  struct Mode {
    Eigen::Vector2d q, amp;
    double phase;
  };
  std::vector<Mode> modes;
  std::uniform_real_distribution<double> phase(0.0, 2.0 * M_PI);
  for (int nx = -5; nx <= 5; ++nx) {
    for (int ny = 0; ny <= 5; ++ny) {
      if (nx * nx + ny * ny > 25 || (ny == 0 && nx <= 0)) continue;
      const double scale = 1.0 / (nx * nx + ny * ny);
      modes.push_back({Eigen::Vector2d(nx, ny) * (2.0 * M_PI / box),
                       Eigen::Vector2d(g(rng), g(rng)) * scale, phase(rng)});
    }
  }
  for (std::size_t ix = 0; ix < side; ++ix) {
    for (std::size_t iy = 0; iy < side; ++iy) {
      const Eigen::Vector2d x{uniform(rng), uniform(rng)};
      Eigen::Vector2d v{0.6 * g(rng), 0.6 * g(rng)};
      for (const auto& m : modes) v += 3.0 * m.amp * std::cos(m.q.dot(x) + m.phase);
      frame.position.push_back(x);
      frame.velocity.push_back(v);
    }
  }
  return frame;
}

void add(CorrelationSums& into, const CorrelationSums& from) {
  for (std::size_t b = 0; b < into.bins(); ++b) {
    into.par[b] += from.par[b];
    into.perp[b] += from.perp[b];
    into.pairs[b] += from.pairs[b];
  }
}

TEST(CorrFft, AgreesWithExactBeyondSixSigma) {
  const double box = 70.0;
  const int frames = 4;
  std::vector<formats::Frame> sample;
  double t = 0.0;
  for (int f = 0; f < frames; ++f) {
    sample.push_back(correlated_frame(11 + static_cast<unsigned>(f), 63, box));
    for (const auto& v : sample.back().velocity) t += v.squaredNorm();
  }
  t /= 2.0 * static_cast<double>(frames * sample.front().size());
  for (double dr : {0.25, 0.5, 1.0}) {
    const double h = default_grid_spacing(dr);
    const double r_max = box / 2;
    const auto bins = static_cast<std::size_t>(std::ceil(r_max / dr - 1e-9));
    CorrelationSums exact(bins);
    CorrelationSums fft(bins);
    Eigen::Vector2d used{0, 0};
    for (const auto& frame : sample) {
      add(exact, correlation_sums_exact(frame, frame.velocity, dr, r_max));
      add(fft, correlation_sums_fft(frame, frame.velocity, dr, r_max, 0.0, h, &used));
    }
    EXPECT_LE(used.x(), h);
    double worst = 0.0;
    double largest = 0.0;
    for (std::size_t b = 0; b < exact.bins(); ++b) {
      if (static_cast<double>(b) * dr < 6.0) continue;
      const double pe = exact.par[b] / exact.pairs[b];
      const double pf = fft.par[b] / fft.pairs[b];
      const double qe = exact.perp[b] / exact.pairs[b];
      const double qf = fft.perp[b] / fft.pairs[b];
      worst = std::max({worst, std::abs(pe - pf), std::abs(qe - qf)});
      largest = std::max({largest, std::abs(pe), std::abs(qe)});
      EXPECT_NEAR(pf, pe, 1e-2 * t) << "dr " << dr << " r " << static_cast<double>(b) * dr;
      EXPECT_NEAR(qf, qe, 1e-2 * t) << "dr " << dr << " r " << static_cast<double>(b) * dr;
    }
    std::printf("dr %.2f h %.4f: worst |fft - exact| = %.2e T (largest |corr| %.2e T)\n", dr,
                used.x(), worst / t, largest / t);
    // The test must be able to fail: the correlations are far from zero.
    EXPECT_GT(largest, 0.05 * t);
  }
}

}  // namespace
}  // namespace gran::analysis
