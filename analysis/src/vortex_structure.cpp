#include "gran/analysis/vortex_structure.hpp"

#include <fftw3.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

#include "fftw_planner.hpp"

namespace gran::analysis {
namespace {

/// An FFTW buffer and plan, released together. FFTW's planner is not thread-safe; plans here are
/// made with FFTW_ESTIMATE on the calling thread only.
class SineTransform2d {
 public:
  explicit SineTransform2d(int side)
      : size_(static_cast<std::size_t>(side) * static_cast<std::size_t>(side)),
        data_(static_cast<double*>(fftw_malloc(sizeof(double) * size_))) {
    if (data_ == nullptr) throw std::bad_alloc();
    plan_ = detail::planned([&] {
      return fftw_plan_r2r_2d(side, side, data_, data_, FFTW_RODFT00, FFTW_RODFT00, FFTW_ESTIMATE);
    });
    if (plan_ == nullptr) {
      fftw_free(data_);
      throw std::runtime_error("vortex structure: FFTW could not plan a " + std::to_string(side) +
                               "^2 sine transform");
    }
  }
  SineTransform2d(const SineTransform2d&) = delete;
  SineTransform2d& operator=(const SineTransform2d&) = delete;
  ~SineTransform2d() {
    detail::destroy_plan(plan_);
    fftw_free(data_);
  }

  [[nodiscard]] std::span<double> data() { return {data_, size_}; }
  /// In place; unnormalised DST-I in both directions (applying it twice multiplies by
  /// 4 (side + 1)^2).
  void execute() { fftw_execute(plan_); }

 private:
  std::size_t size_;
  double* data_;
  fftw_plan plan_ = nullptr;
};

double finite_or_zero(double value) {
  return std::isfinite(value) ? value : 0.0;
}

/// Vertex of the parabola through (-1, a), (0, b), (1, c), clamped to half a bin.
double parabola_vertex(double a, double b, double c) {
  const double curvature = a - 2.0 * b + c;
  if (curvature == 0.0) return 0.0;
  return std::clamp(0.5 * (a - c) / curvature, -0.5, 0.5);
}

VortexCentre locate(const FlowGrid& grid, const VortexStructure& fields, int row_first,
                    int row_last) {
  const int side = grid.side();
  VortexCentre centre;
  double best = 0.0;
  int best_x = 0;
  int best_y = 0;
  for (int iy = row_first; iy < row_last; ++iy) {
    for (int ix = 0; ix < side; ++ix) {
      const double psi = fields.stream_function[static_cast<std::size_t>(iy * side + ix)];
      if (std::abs(psi) > best) {
        best = std::abs(psi);
        best_x = ix;
        best_y = iy;
      }
    }
  }
  if (!(best > 0.0)) return centre;
  const auto psi_at = [&](int ix, int iy) {
    return fields.stream_function[static_cast<std::size_t>(iy * side + ix)];
  };
  centre.found = true;
  centre.stream_function = psi_at(best_x, best_y);
  centre.vorticity = fields.vorticity[static_cast<std::size_t>(best_y * side + best_x)];
  double dx = 0.0;
  double dy = 0.0;
  if (best_x > 0 && best_x < side - 1) {
    dx = parabola_vertex(psi_at(best_x - 1, best_y), centre.stream_function,
                         psi_at(best_x + 1, best_y));
  }
  if (best_y > 0 && best_y < side - 1) {
    dy = parabola_vertex(psi_at(best_x, best_y - 1), centre.stream_function,
                         psi_at(best_x, best_y + 1));
  }
  centre.x = grid.centre(best_x) + dx * grid.bin;
  centre.y = grid.centre(best_y) + dy * grid.bin;
  return centre;
}

}  // namespace

VortexStructure vortex_structure(const FlowGrid& grid, std::span<const double> u_x,
                                 std::span<const double> u_y) {
  const std::size_t n_bins = grid.bins();
  if (u_x.size() != n_bins || u_y.size() != n_bins) {
    throw std::invalid_argument("vortex structure: expected " + std::to_string(n_bins) +
                                " bins, found " + std::to_string(u_x.size()) + " and " +
                                std::to_string(u_y.size()));
  }
  const int side = grid.side();
  const double h = grid.bin;
  const auto at = [side](std::span<const double> field, int ix, int iy) {
    return finite_or_zero(field[static_cast<std::size_t>(iy * side + ix)]);
  };
  // Central difference inside, one-sided at the edges; zero along an axis of a single bin.
  const auto derivative = [&](std::span<const double> field, int ix, int iy, int along_x) {
    const int i = along_x ? ix : iy;
    if (side < 2) return 0.0;
    const int lo = std::max(0, i - 1);
    const int hi = std::min(side - 1, i + 1);
    const double f_lo = along_x ? at(field, lo, iy) : at(field, ix, lo);
    const double f_hi = along_x ? at(field, hi, iy) : at(field, ix, hi);
    return (f_hi - f_lo) / (static_cast<double>(hi - lo) * h);
  };

  VortexStructure fields;
  fields.vorticity.resize(n_bins);
  for (int iy = 0; iy < side; ++iy) {
    for (int ix = 0; ix < side; ++ix) {
      fields.vorticity[static_cast<std::size_t>(iy * side + ix)] =
          derivative(u_y, ix, iy, 1) - derivative(u_x, ix, iy, 0);
    }
  }

  // lap psi = -w in sine space: the five-point Laplacian's eigenvalue for mode k (0-based) along
  // one axis is (2 cos(pi (k + 1) / (side + 1)) - 2) / h^2.
  SineTransform2d transform(side);
  std::span<double> data = transform.data();
  std::copy(fields.vorticity.begin(), fields.vorticity.end(), data.begin());
  transform.execute();
  std::vector<double> eigen(static_cast<std::size_t>(side));
  for (int k = 0; k < side; ++k) {
    eigen[static_cast<std::size_t>(k)] =
        (2.0 * std::cos(std::numbers::pi * (k + 1) / (side + 1)) - 2.0) / (h * h);
  }
  const double normalisation = 4.0 * (side + 1.0) * (side + 1.0);
  for (int ky = 0; ky < side; ++ky) {
    for (int kx = 0; kx < side; ++kx) {
      const std::size_t k = static_cast<std::size_t>(ky * side + kx);
      data[k] =
          -data[k] / ((eigen[static_cast<std::size_t>(kx)] + eigen[static_cast<std::size_t>(ky)]) *
                      normalisation);
    }
  }
  transform.execute();
  fields.stream_function.assign(data.begin(), data.end());

  fields.upper = locate(grid, fields, grid.half_bins + 1, side);
  fields.lower = locate(grid, fields, 0, grid.half_bins);
  return fields;
}

}  // namespace gran::analysis
