// The Hankel relations (structure_factor_hankel.hpp) on a driven run: the S_par(k), S_perp(k)
// transformed from corr's real-space correlations against the direct structure factors of
// the same frames. The trajectory (white noise, constant restitution e = 0.97, nu = 0.5,
// N = 800, L = 35.4 sigma, T = 1, 100 frames 2 sigma/v0 apart) is made by the ctest fixture
// structure_driven_run; its path comes in GRAN_STRUCTURE_DRIVEN_RUN. S_perp rises to about
// 3 T in the first bin (k = 2 pi / L): the velocities are strongly correlated across the box.
//
// Truncation. corr sums pairs out to r = L/2 only; the box's corners (pairs at L/2 < r <=
// L/sqrt(2), a fraction 1 - pi/4 of all pairs) are missing from the relations. Here they
// carry about 0.2 T of S_perp in the first bin, many block errors, and less, alternating in
// sign from bin to bin, above it. The test measures the corners' contribution directly - the
// pair sum of the direct S(k) restricted to the corner pairs, over the bin's wave vectors -
// and checks, bin by bin for k <= 6 (2 pi / L),
//   direct S(k) = Hankel S(k) from corr (r < L/2) + corner sum (r > L/2),
// and that without the corner sum the first transverse bin would fail.
//
// Isotropy. The relations replace the average over the bin's few wave vectors by the
// continuous average over directions, exact when the correlations do not depend on the
// direction of the pair separation. Correlations spanning a periodic box do (its modes lie
// along the axes): with the paper's e(u) at T = 30 (N = 800) that error is of the size of the
// corner sum itself, 0.1 - 0.2 T or 3 - 5 block errors in bins 2 - 3; with e = 0.97 it is
// below the errors.
//
// Errors. The three terms come from the same frames and are strongly correlated, so the
// error of their difference is not the quadrature sum of their errors: it is taken from the
// scatter of the difference over 10 blocks of 10 frames (20 sigma/v0). Per bin the difference
// over its block error is then t-distributed with 9 degrees of freedom: P(|t| > 5) = 7e-4,
// under 1 % for the 12 values tested together. Corr's bins of 0.05 sigma keep the error of
// the bin-averaged Bessel functions at (k dr)^2 / 24 < 2e-4 relative for k <= 1.2 / sigma.

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <cmath>
#include <complex>
#include <cstdio>
#include <numbers>
#include <string>
#include <tuple>
#include <vector>

#include "gran/analysis/block_average.hpp"
#include "gran/analysis/structure_factor.hpp"
#include "gran/analysis/structure_factor_hankel.hpp"
#include "gran/analysis/velocity_correlation.hpp"
#include "gran/formats/trajectory_reader.hpp"

namespace gran::analysis {
namespace {

constexpr double pi = std::numbers::pi;
constexpr std::size_t tested_bins = 6;  // |n| = 1 .. 6: k up to 1.2 / sigma at L = 35.4
constexpr std::size_t blocks = 10;

struct WaveVector {
  int nx;
  int ny;
  std::size_t bin;
};

// The half-plane wave vectors (ny > 0, or ny = 0 and nx > 0) of bins 1 .. tested_bins of width
// 2 pi / L, with structure_factor.hpp's edge rule (an integer |n| opens its bin).
std::vector<WaveVector> half_plane_vectors() {
  std::vector<WaveVector> out;
  const int reach = static_cast<int>(tested_bins) + 1;
  for (int ny = 0; ny <= reach; ++ny) {
    for (int nx = -reach; nx <= reach; ++nx) {
      if (ny == 0 && nx <= 0) continue;
      const double n = std::hypot(nx, ny);
      const auto bin = static_cast<std::size_t>(std::floor(n * (1.0 + 1e-9)));
      if (bin >= 1 && bin <= tested_bins) out.push_back({nx, ny, bin});
    }
  }
  return out;
}

// One frame's pair sums over the corner pairs (minimum-image separation beyond L/2) for every
// wave vector: sum_pairs (u_j . a)(u_l . a) cos(k . r), a = k^ (par) or k^ turned by 90
// degrees (perp), velocities relative to the frame's mean; summed per bin, 2/N applied.
struct CornerSums {
  std::vector<double> par = std::vector<double>(tested_bins + 1, 0.0);
  std::vector<double> perp = std::vector<double>(tested_bins + 1, 0.0);
};

CornerSums corner_sums(const formats::Frame& frame, const std::vector<WaveVector>& vectors) {
  const double length = frame.box.x();
  const std::size_t n = frame.position.size();
  Eigen::Vector2d mean = Eigen::Vector2d::Zero();
  for (const auto& v : frame.velocity) mean += v;
  mean /= static_cast<double>(n);
  const double q = 2 * pi / length;
  const int reach = static_cast<int>(tested_bins) + 1;
  std::vector<std::complex<double>> ex(2 * static_cast<std::size_t>(reach) + 1);
  std::vector<std::complex<double>> ey(static_cast<std::size_t>(reach) + 1);
  CornerSums out;
  for (std::size_t j = 0; j < n; ++j) {
    const Eigen::Vector2d uj = frame.velocity[j] - mean;
    for (std::size_t l = j + 1; l < n; ++l) {
      Eigen::Vector2d d = frame.position[l] - frame.position[j];
      d.x() -= length * std::round(d.x() / length);
      d.y() -= length * std::round(d.y() / length);
      if (d.squaredNorm() <= 0.25 * length * length) continue;
      const Eigen::Vector2d ul = frame.velocity[l] - mean;
      // exp(i nx q dx) and exp(i ny q dy) by repeated multiplication.
      const std::complex<double> sx = std::polar(1.0, q * d.x());
      const std::complex<double> sy = std::polar(1.0, q * d.y());
      ex[static_cast<std::size_t>(reach)] = 1.0;
      for (int m = 1; m <= reach; ++m) {
        ex[static_cast<std::size_t>(reach + m)] = ex[static_cast<std::size_t>(reach + m - 1)] * sx;
        ex[static_cast<std::size_t>(reach - m)] =
            std::conj(ex[static_cast<std::size_t>(reach + m)]);
      }
      ey[0] = 1.0;
      for (int m = 1; m <= reach; ++m)
        ey[static_cast<std::size_t>(m)] = ey[static_cast<std::size_t>(m - 1)] * sy;
      const double xx = uj.x() * ul.x();
      const double yy = uj.y() * ul.y();
      const double xy = uj.x() * ul.y() + uj.y() * ul.x();
      for (const WaveVector& w : vectors) {
        const double c =
            (ex[static_cast<std::size_t>(reach + w.nx)] * ey[static_cast<std::size_t>(w.ny)])
                .real();
        const double norm2 = static_cast<double>(w.nx * w.nx + w.ny * w.ny);
        const double cx2 = w.nx * w.nx / norm2;
        const double cy2 = w.ny * w.ny / norm2;
        const double cxy = w.nx * w.ny / norm2;
        // (u_j . a)(u_l . a) for a = (cx, cy) and for a = (-cy, cx).
        out.par[w.bin] += c * (cx2 * xx + cy2 * yy + cxy * xy);
        out.perp[w.bin] += c * (cy2 * xx + cx2 * yy - cxy * xy);
      }
    }
  }
  const double scale = 2.0 / static_cast<double>(n);
  for (std::size_t b = 0; b <= tested_bins; ++b) {
    out.par[b] *= scale;
    out.perp[b] *= scale;
  }
  return out;
}

TEST(StructureDrivenEndToEnd, HankelRelationsPlusCornersGiveTheDirectStructureFactors) {
  const formats::TrajectoryReader reader(GRAN_STRUCTURE_DRIVEN_RUN);
  const Eigen::Vector2d box = reader.info().first_box;
  const double length = box.x();
  VelocityCorrelationConfig corr_params;
  corr_params.dr = 0.05;
  corr_params.r_max = 0.5 * length;
  corr_params.method = CorrelationMethod::exact;
  StructureFactorConfig sf_params;
  sf_params.dk = default_dk(box);
  sf_params.k_max = (static_cast<double>(tested_bins) + 1.0) * sf_params.dk * (1.0 - 1e-6);
  sf_params.method = StructureFactorMethod::direct;
  const std::vector<WaveVector> vectors = half_plane_vectors();

  const std::size_t frames = reader.frame_count();
  ASSERT_EQ(frames % blocks, 0U);
  const std::size_t per_block = frames / blocks;
  // Per block and bin: direct - Hankel - corners, and the corners alone, for par and perp.
  std::vector<std::vector<double>> diff_par(tested_bins + 1), diff_perp(tested_bins + 1);
  std::vector<std::vector<double>> corner_par(tested_bins + 1), corner_perp(tested_bins + 1);
  std::size_t particles = 0;
  for (std::size_t b = 0; b < blocks; ++b) {
    VelocityCorrelation corr(corr_params);
    StructureFactor sf(sf_params);
    CornerSums corner;
    for (std::size_t f = b * per_block; f < (b + 1) * per_block; ++f) {
      const formats::Frame frame = reader.read_frame(f);
      particles = frame.position.size();
      corr.accumulate(frame);
      sf.accumulate(frame);
      const CornerSums one = corner_sums(frame, vectors);
      for (std::size_t q = 1; q <= tested_bins; ++q) {
        corner.par[q] += one.par[q] / static_cast<double>(per_block);
        corner.perp[q] += one.perp[q] / static_cast<double>(per_block);
      }
    }
    const CorrelationResult c = corr.result(1);
    const StructureFactorResult s = sf.result(1);
    // The Hankel relations at each wave vector's |k|, averaged over the bin like the direct sum.
    std::vector<double> k;
    for (const WaveVector& w : vectors) k.push_back(sf_params.dk * std::hypot(w.nx, w.ny));
    const StructureFromCorrelation h = structure_from_correlation(
        c.r_lower, c.r_upper, c.pairs, c.par, c.perp, particles, c.temperature, k);
    std::vector<double> h_par(tested_bins + 1, 0.0), h_perp(tested_bins + 1, 0.0),
        count(tested_bins + 1, 0.0);
    for (std::size_t v = 0; v < vectors.size(); ++v) {
      h_par[vectors[v].bin] += h.s_par[v];
      h_perp[vectors[v].bin] += h.s_perp[v];
      count[vectors[v].bin] += 1.0;
    }
    for (std::size_t q = 1; q <= tested_bins; ++q) {
      ASSERT_EQ(s.wave_vectors[q], 2.0 * count[q]) << "bin " << q;
      // The direct sums count each wave vector for itself and for -k; the corner sums once.
      const double corner_par_q = corner.par[q] / count[q];
      const double corner_perp_q = corner.perp[q] / count[q];
      diff_par[q].push_back(s.s_par[q].mean - h_par[q] / count[q] - corner_par_q);
      diff_perp[q].push_back(s.s_perp[q].mean - h_perp[q] / count[q] - corner_perp_q);
      corner_par[q].push_back(corner_par_q);
      corner_perp[q].push_back(corner_perp_q);
    }
  }

  for (std::size_t q = 1; q <= tested_bins; ++q) {
    for (const auto& [name, diff, corner] : {std::tuple{"par", &diff_par[q], &corner_par[q]},
                                             std::tuple{"perp", &diff_perp[q], &corner_perp[q]}}) {
      const MeanError d = block_average(*diff, blocks);
      const MeanError cs = block_average(*corner, blocks);
      std::printf("bin %zu %s: direct - Hankel - corners = %+.4f +- %.4f, corners %+.4f +- %.4f\n",
                  q, name, d.mean, d.error, cs.mean, cs.error);
      ASSERT_TRUE(std::isfinite(d.error) && d.error > 0.0);
      EXPECT_LT(std::abs(d.mean), 5.0 * d.error) << name << " bin " << q;
      // Without the corners the first transverse bin fails the same test.
      if (q == 1 && std::string(name) == "perp") {
        EXPECT_GT(std::abs(cs.mean), 5.0 * d.error);
      }
    }
  }
}

}  // namespace
}  // namespace gran::analysis
