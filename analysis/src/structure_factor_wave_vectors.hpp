#pragma once
// The half plane of box wave vectors both structure-factor methods visit, and how one wave
// vector's Fourier sums enter the bins (shared so the two methods count alike).

#include <Eigen/Core>
#include <cmath>
#include <cstddef>
#include <numbers>
#include <vector>

#include "gran/analysis/structure_factor.hpp"

namespace gran::analysis::detail {

/// |k| scaled up by 1 + 1e-9 before it is compared with a bin edge or k_max: the default bin
/// width 2 pi / L puts every wave vector of integer |n| exactly on an edge, where rounding
/// would otherwise pick the bin. So a wave vector on an edge belongs to the bin above it, and
/// one on k_max is left out.
inline double edge_scaled(double k) {
  return k * (1.0 + 1e-9);
}

/// Wave vectors k = (nx qx, ny qy), q = 2 pi / L, with 0 < |k| < k_max in the half plane
/// ny > 0 or (ny = 0, nx > 0), as rows of fixed ny: nx from first_nx[ny] to -first_nx[ny]
/// for ny > 0 (row 0: 1 .. nx_max_row0).
struct HalfPlane {
  double qx = 0.0, qy = 0.0;  ///< 1/sigma
  int nx_max = 0;             ///< largest |nx| of any row
  int ny_max = 0;             ///< last row
  std::vector<int> row_nx;    ///< per row ny: largest |nx| with |k| < k_max (-1: empty row)
  std::size_t count = 0;      ///< wave vectors in the half plane

  HalfPlane(const Eigen::Vector2d& box, double k_max)
      : qx(2.0 * std::numbers::pi / box.x()), qy(2.0 * std::numbers::pi / box.y()) {
    ny_max = static_cast<int>(std::ceil(k_max / qy));
    while (ny_max > 0 && edge_scaled(static_cast<double>(ny_max) * qy) >= k_max) --ny_max;
    row_nx.assign(static_cast<std::size_t>(ny_max) + 1, -1);
    for (int ny = 0; ny <= ny_max; ++ny) {
      const double ky = ny * qy;
      int n = static_cast<int>(std::ceil(std::sqrt(std::max(0.0, k_max * k_max - ky * ky)) / qx));
      while (n >= 0 && edge_scaled(std::hypot(n * qx, ky)) >= k_max) --n;
      row_nx[static_cast<std::size_t>(ny)] = n;
      nx_max = std::max(nx_max, n);
      count +=
          ny == 0 ? static_cast<std::size_t>(std::max(n, 0)) : static_cast<std::size_t>(2 * n + 1);
    }
  }
  [[nodiscard]] int first_nx(int ny) const {
    return ny == 0 ? 1 : -row_nx[static_cast<std::size_t>(ny)];
  }
  [[nodiscard]] int last_nx(int ny) const { return row_nx[static_cast<std::size_t>(ny)]; }
};

/// Adds the wave vector k = (kx, ky) with momentum sums F_x = (xr, xi), F_y = (yr, yi) to its
/// bin: |k.F|^2 / (N k^2) into par, |p.F|^2 / (N k^2) into perp, each twice (k and -k).
struct Binner {
  double inv_dk = 0.0;
  double inv_n = 0.0;
  StructureSums* sums = nullptr;

  void add(double kx, double ky, double xr, double xi, double yr, double yi) const {
    const double k2 = kx * kx + ky * ky;
    const double k = std::sqrt(k2);
    const auto bin = static_cast<std::size_t>(edge_scaled(k) * inv_dk);
    if (bin >= sums->bins()) return;
    const double par_r = kx * xr + ky * yr;
    const double par_i = kx * xi + ky * yi;
    const double perp_r = kx * yr - ky * xr;
    const double perp_i = kx * yi - ky * xi;
    const double weight = 2.0 * inv_n / k2;
    sums->par[bin] += weight * (par_r * par_r + par_i * par_i);
    sums->perp[bin] += weight * (perp_r * perp_r + perp_i * perp_i);
    sums->wave_vectors[bin] += 2.0;
    sums->k_sum[bin] += 2.0 * k;
  }
};

/// Checks the plain-array arguments of both methods; throws std::invalid_argument.
void check_structure_input(const Eigen::Vector2d& box, std::size_t positions,
                           std::size_t velocities, double dk, double k_max);

}  // namespace gran::analysis::detail
