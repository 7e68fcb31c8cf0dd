// The gridded method of the structure factors: a type-1 non-uniform FFT in two dimensions.
// Each velocity component c_j is spread as c_j phi((x - x_j) / (w h / 2)) phi((y - y_j) /
// (w h / 2)) onto a periodic grid of spacing h. By Poisson summation the grid's discrete
// transform at a wave vector k on the box lattice is
//   G(k) = sum_j c_j e^{-i k . r_j} Phi(k) / h^2 + aliases (the same sums at k + 2 pi m / h, m !=
//   0),
// Phi the continuous transform of the truncated window; dividing by Phi / h^2 leaves the exact
// sum plus aliases suppressed by Phi(k + 2 pi m / h) / Phi(k). FFTW's forward transform has the
// sign e^{-ik.r}: it gives the complex conjugate of the sum the header defines, which leaves
// |k.F|^2 and |p.F|^2 unchanged.

#include <fftw3.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <memory>
#include <new>
#include <numbers>
#include <stdexcept>
#include <vector>

#include "fftw_planner.hpp"
#include "gran/analysis/memory_budget.hpp"
#include "gran/analysis/structure_factor.hpp"
#include "number_text.hpp"
#include "structure_factor_wave_vectors.hpp"

namespace gran::analysis {
namespace {

struct FftwFree {
  void operator()(void* p) const { fftw_free(p); }
};
struct FftwPlanDestroy {
  void operator()(fftw_plan p) const { detail::destroy_plan(p); }
};
using RealArray = std::unique_ptr<double[], FftwFree>;
using ComplexArray = std::unique_ptr<fftw_complex[], FftwFree>;
using Plan = std::unique_ptr<std::remove_pointer_t<fftw_plan>, FftwPlanDestroy>;

template <class Array, class T>
Array fftw_array(std::size_t count) {
  auto* p = static_cast<T*>(fftw_malloc(sizeof(T) * count));
  if (p == nullptr) throw std::bad_alloc();
  return Array(p);
}

/// Whether m has no prime factor above 7 (FFTW's fast sizes).
bool fast_fft_size(int m) {
  for (const int p : {2, 3, 5, 7}) {
    while (m % p == 0) m /= p;
  }
  return m == 1;
}

int next_fast_fft_size(int n) {
  while (!fast_fft_size(n)) ++n;
  return n;
}

/// The exponential-of-semicircle window of Barnett, Magland & af Klinteberg (SIAM J. Sci.
/// Comput. 41, C479, 2019), with their shape parameter for an oversampling sigma.
struct Window {
  int width;    ///< grid points per axis
  double beta;  ///< shape

  Window(int w, double sigma) : width(w), beta(0.98 * std::numbers::pi * w * (1.0 - 0.5 / sigma)) {}
  [[nodiscard]] double operator()(double z) const {
    const double s = 1.0 - z * z;
    return s > 0.0 ? std::exp(beta * (std::sqrt(s) - 1.0)) : 0.0;
  }
  /// Phi(k) / h for the mode n of an M-point axis: (w / 2) int_{-1}^{1} phi(z)
  /// cos(pi n w z / M) dz, by the midpoint rule on `nodes` points (the integrand is smooth
  /// inside and within e^{-beta} of zero at the ends).
  [[nodiscard]] std::vector<double> transform(int modes, int m) const {
    constexpr int nodes = 1000;
    std::vector<double> z(nodes), phi(nodes);
    const double dz = 2.0 / nodes;
    for (int q = 0; q < nodes; ++q) {
      z[static_cast<std::size_t>(q)] = -1.0 + (q + 0.5) * dz;
      phi[static_cast<std::size_t>(q)] = (*this)(z[static_cast<std::size_t>(q)]);
    }
    std::vector<double> out(static_cast<std::size_t>(modes) + 1);
    for (int n = 0; n <= modes; ++n) {
      const double a = std::numbers::pi * n * width / m;
      double sum = 0.0;
      for (std::size_t q = 0; q < z.size(); ++q) sum += phi[q] * std::cos(a * z[q]);
      out[static_cast<std::size_t>(n)] = 0.5 * width * sum * dz;
    }
    return out;
  }
};

double wrap(double x, double length) {
  const double w = x - length * std::floor(x / length);
  return w >= length ? 0.0 : w;
}

/// Grid indices and window weights of one particle along one axis.
void axis_weights(double x, double length, int m, const Window& window, std::vector<int>& index,
                  std::vector<double>& weight) {
  const double u = wrap(x, length) / (length / m);
  const double half = 0.5 * window.width;
  const int first = static_cast<int>(std::ceil(u - half));
  for (int t = 0; t < window.width; ++t) {
    const auto at = static_cast<std::size_t>(t);
    weight[at] = window((first + t - u) / half);
    index[at] = ((first + t) % m + m) % m;
  }
}

}  // namespace

/// Grids, spectra, plan and window transforms for one grid size, kept between frames.
struct GriddedStructure::Workspace {
  Workspace(int mx_, int my_, const Window& window, int nx_max, int ny_max)
      : mx(mx_),
        my(my_),
        modes_x(nx_max),
        modes_y(ny_max),
        real_size(static_cast<std::size_t>(mx_) * static_cast<std::size_t>(my_)),
        half_y(static_cast<std::size_t>(my_) / 2 + 1),
        grid_x(fftw_array<RealArray, double>(real_size)),
        grid_y(fftw_array<RealArray, double>(real_size)),
        spec_x(fftw_array<ComplexArray, fftw_complex>(static_cast<std::size_t>(mx_) * half_y)),
        spec_y(fftw_array<ComplexArray, fftw_complex>(static_cast<std::size_t>(mx_) * half_y)),
        // FFTW_ESTIMATE plans never touch the arrays, so planning before filling is safe.
        forward(detail::planned([&] {
          return fftw_plan_dft_r2c_2d(mx_, my_, grid_x.get(), spec_x.get(), FFTW_ESTIMATE);
        })),
        deconvolve_x(window.transform(nx_max, mx_)),
        deconvolve_y(window.transform(ny_max, my_)) {
    if (!forward) throw std::runtime_error("structure factor: FFTW could not make a plan");
  }

  int mx, my, modes_x, modes_y;
  std::size_t real_size, half_y;
  RealArray grid_x, grid_y;
  ComplexArray spec_x, spec_y;
  Plan forward;
  std::vector<double> deconvolve_x, deconvolve_y;  ///< Phi / h per |n|
};

GriddedStructure::GriddedStructure(double oversampling, int window_width)
    : oversampling_(oversampling), window_width_(window_width) {
  if (!(oversampling_ >= 1.5 && oversampling_ <= 4.0)) {
    throw std::invalid_argument("structure factor: oversampling must be in [1.5, 4], found " +
                                detail::number_text(oversampling_));
  }
  if (window_width_ < 4 || window_width_ > 12) {
    throw std::invalid_argument(
        "structure factor: window width must be 4 .. 12 grid points, "
        "found " +
        std::to_string(window_width_));
  }
}
GriddedStructure::GriddedStructure(GriddedStructure&&) noexcept = default;
GriddedStructure& GriddedStructure::operator=(GriddedStructure&&) noexcept = default;
GriddedStructure::~GriddedStructure() = default;

Eigen::Vector2i GriddedStructure::grid_size() const {
  return workspace_ ? Eigen::Vector2i{workspace_->mx, workspace_->my} : Eigen::Vector2i{0, 0};
}

StructureSums GriddedStructure::compute(const Eigen::Vector2d& box,
                                        std::span<const Eigen::Vector2d> position,
                                        std::span<const Eigen::Vector2d> velocity, double dk,
                                        double k_max) {
  detail::check_structure_input(box, position.size(), velocity.size(), dk, k_max);
  const detail::HalfPlane plane(box, k_max);
  const Window window(window_width_, oversampling_);
  const auto axis_size = [&](int modes) {
    const auto wanted = static_cast<int>(std::ceil(oversampling_ * 2.0 * std::max(modes, 1)));
    return next_fast_fft_size(std::max(wanted, 2 * window_width_));
  };
  const int mx = axis_size(plane.nx_max);
  const int my = axis_size(plane.ny_max);
  if (!workspace_ || workspace_->mx != mx || workspace_->my != my ||
      workspace_->modes_x != plane.nx_max || workspace_->modes_y != plane.ny_max) {
    workspace_.reset();  // free the old grid before allocating the new one
    // 32 bytes a point; checked once per grid size, not per frame.
    require_memory(32.0 * mx * my, "--kmax " + detail::number_text(k_max),
                   "the gridded method's grid in a box of " + detail::number_text(box.x()) + " x " +
                       detail::number_text(box.y()) + " sigma",
                   "use a smaller --kmax");
    workspace_ = std::make_unique<Workspace>(mx, my, window, plane.nx_max, plane.ny_max);
  }
  Workspace& ws = *workspace_;
  double* gx = ws.grid_x.get();
  double* gy = ws.grid_y.get();
  std::fill(gx, gx + ws.real_size, 0.0);
  std::fill(gy, gy + ws.real_size, 0.0);

  const auto w = static_cast<std::size_t>(window_width_);
  std::vector<int> ix(w), iy(w);
  std::vector<double> wx(w), wy(w);
  for (std::size_t j = 0; j < position.size(); ++j) {
    axis_weights(position[j].x(), box.x(), mx, window, ix, wx);
    axis_weights(position[j].y(), box.y(), my, window, iy, wy);
    for (std::size_t a = 0; a < w; ++a) {
      const std::size_t row = static_cast<std::size_t>(ix[a]) * static_cast<std::size_t>(my);
      const double cx = velocity[j].x() * wx[a];
      const double cy = velocity[j].y() * wx[a];
      for (std::size_t b = 0; b < w; ++b) {
        const std::size_t at = row + static_cast<std::size_t>(iy[b]);
        gx[at] += cx * wy[b];
        gy[at] += cy * wy[b];
      }
    }
  }
  fftw_execute_dft_r2c(ws.forward.get(), gx, ws.spec_x.get());
  fftw_execute_dft_r2c(ws.forward.get(), gy, ws.spec_y.get());

  StructureSums sums(structure_bins(dk, k_max));
  const detail::Binner binner{1.0 / dk, 1.0 / static_cast<double>(position.size()), &sums};
  for (int ny = 0; ny <= plane.ny_max; ++ny) {
    const double dy = ws.deconvolve_y[static_cast<std::size_t>(ny)];
    for (int nx = plane.first_nx(ny); nx <= plane.last_nx(ny); ++nx) {
      const double d = 1.0 / (ws.deconvolve_x[static_cast<std::size_t>(std::abs(nx))] * dy);
      const std::size_t at = static_cast<std::size_t>(nx < 0 ? nx + mx : nx) * ws.half_y +
                             static_cast<std::size_t>(ny);
      const fftw_complex& fx = ws.spec_x[at];
      const fftw_complex& fy = ws.spec_y[at];
      binner.add(nx * plane.qx, ny * plane.qy, fx[0] * d, fx[1] * d, fy[0] * d, fy[1] * d);
    }
  }
  return sums;
}

}  // namespace gran::analysis
