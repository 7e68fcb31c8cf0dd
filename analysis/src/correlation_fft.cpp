// FFT sums for the velocity correlation functions. Density n(g) and velocity fields
// w_a(g) = sum_{i in cell g} v_ia are assigned to the nearest grid point; with FFTW's
// unnormalised transforms, IFFT(conj(A) B)(d) / M^2 = sum_g a(g) b(g + d) = sum over ordered
// pairs (i, j) whose cells are d apart of a_i b_j. Four correlations are needed: nn (pair
// counts), xx, yy and the symmetric xy + yx; all four are even in d, so each unordered pair
// appears once at d and once at -d and we bin the half plane d_y >= 0 (the d_y = 0 line and
// d_y = My/2 line, which hold both d and -d, with weight 1/2).

#include <fftw3.h>

#include <algorithm>
#include <cmath>
#include <complex>
#include <cstddef>
#include <new>
#include <stdexcept>
#include <vector>

#include "fftw_planner.hpp"
#include "gran/analysis/memory_budget.hpp"
#include "gran/analysis/velocity_correlation.hpp"
#include "number_text.hpp"

namespace gran::analysis {
namespace {

/// fftw_malloc'd array (aligned for SIMD), freed on destruction.
template <class T>
class FftwBuffer {
 public:
  explicit FftwBuffer(std::size_t count)
      : data_(static_cast<T*>(fftw_malloc(sizeof(T) * count))), count_(count) {
    if (data_ == nullptr) throw std::bad_alloc();
  }
  FftwBuffer(const FftwBuffer&) = delete;
  FftwBuffer& operator=(const FftwBuffer&) = delete;
  ~FftwBuffer() { fftw_free(data_); }
  T* data() { return data_; }
  T& operator[](std::size_t i) { return data_[i]; }
  [[nodiscard]] std::size_t size() const { return count_; }

 private:
  T* data_;
  std::size_t count_;
};

class FftwPlan {
 public:
  explicit FftwPlan(fftw_plan plan) : plan_(plan) {
    if (plan_ == nullptr) throw std::runtime_error("correlation: FFTW could not make a plan");
  }
  FftwPlan(const FftwPlan&) = delete;
  FftwPlan& operator=(const FftwPlan&) = delete;
  ~FftwPlan() { detail::destroy_plan(plan_); }
  void execute() const { fftw_execute(plan_); }
  /// The same transform on other arrays of the same size and alignment (both fftw_malloc'd).
  void execute_r2c(double* in, fftw_complex* out) const { fftw_execute_dft_r2c(plan_, in, out); }

 private:
  fftw_plan plan_;
};

/// Smallest even n' >= n whose prime factors are all 2, 3, 5 or 7 (FFTW is fastest there).
int smooth_size(int n) {
  for (int m = std::max(n + n % 2, 2);; m += 2) {
    int r = m;
    for (int p : {2, 3, 5, 7}) {
      while (r % p == 0) r /= p;
    }
    if (r == 1) return m;
  }
}

double wrap(double x, double length) {
  const double w = x - length * std::floor(x / length);
  return w >= length ? 0.0 : w;
}

}  // namespace

/// Grid buffers and FFTW plans for one grid size, kept between frames: allocating and first
/// touching ~100 MB per frame cost a quarter of the time at N = 112768.
struct FftCorrelator::Workspace {
  Workspace(int mx_, int my_)
      : mx(mx_),
        my(my_),
        real_size(static_cast<std::size_t>(mx_) * static_cast<std::size_t>(my_)),
        complex_size(static_cast<std::size_t>(mx_) * (static_cast<std::size_t>(my_) / 2 + 1)),
        real(real_size),
        work(complex_size),
        spec_n(complex_size),
        spec_x(complex_size),
        spec_y(complex_size),
        // FFTW_ESTIMATE plans never touch the arrays, so planning before filling is safe.
        forward(detail::planned([&] {
          return fftw_plan_dft_r2c_2d(mx_, my_, real.data(), work.data(), FFTW_ESTIMATE);
        })),
        backward(detail::planned([&] {
          return fftw_plan_dft_c2r_2d(mx_, my_, work.data(), real.data(), FFTW_ESTIMATE);
        })) {}

  int mx, my;
  std::size_t real_size, complex_size;
  FftwBuffer<double> real;
  FftwBuffer<fftw_complex> work;
  // Spectra of the density and of both velocity components.
  FftwBuffer<fftw_complex> spec_n, spec_x, spec_y;
  FftwPlan forward, backward;
};

FftCorrelator::FftCorrelator() = default;
FftCorrelator::FftCorrelator(FftCorrelator&&) noexcept = default;
FftCorrelator& FftCorrelator::operator=(FftCorrelator&&) noexcept = default;
FftCorrelator::~FftCorrelator() = default;

CorrelationSums correlation_sums_fft(const FrameView& frame,
                                     std::span<const Eigen::Vector2d> velocity, double dr,
                                     double r_max, double r_min, double grid_spacing,
                                     Eigen::Vector2d* used_spacing) {
  FftCorrelator correlator;
  return correlator.compute(frame, velocity, dr, r_max, r_min, grid_spacing, used_spacing);
}

CorrelationSums FftCorrelator::compute(const FrameView& frame,
                                       std::span<const Eigen::Vector2d> velocity, double dr,
                                       double r_max, double r_min, double grid_spacing,
                                       Eigen::Vector2d* used_spacing) {
  if (velocity.size() != frame.size()) {
    throw std::invalid_argument("correlation: velocity count differs from particle count");
  }
  if (!(dr > 0.0) || !(r_max > 0.0) || !(grid_spacing > 0.0)) {
    throw std::invalid_argument("correlation: dr, r_max and the grid spacing must be positive");
  }
  const auto bins = static_cast<std::size_t>(std::ceil(r_max / dr - 1e-9));
  CorrelationSums sums(bins);
  const double lx = frame.box.x();
  const double ly = frame.box.y();
  // The grid covers the whole box: one that does not fit in memory (a real and three complex
  // arrays, 32 bytes a point), or whose edge would overflow an int, is refused before any
  // allocation.
  const double points = std::ceil(lx / grid_spacing) * std::ceil(ly / grid_spacing);
  const auto grid = [&] {
    return "the fft grid of a box of " + detail::number_text(lx) + " x " + detail::number_text(ly) +
           " sigma at spacing " + detail::number_text(grid_spacing) + " sigma (" +
           detail::number_text(points) + " points)";
  };
  if (!(std::max(lx, ly) / grid_spacing < 1e9)) {
    throw std::invalid_argument("--dr: " + grid() +
                                " is too fine; use a larger --dr or --method exact");
  }
  const int mx = smooth_size(static_cast<int>(std::ceil(lx / grid_spacing - 1e-9)));
  const int my = smooth_size(static_cast<int>(std::ceil(ly / grid_spacing - 1e-9)));
  const double hx = lx / mx;
  const double hy = ly / my;
  if (used_spacing != nullptr) *used_spacing = {hx, hy};
  const auto umx = static_cast<std::size_t>(mx);
  const auto umy = static_cast<std::size_t>(my);
  const std::size_t half_y = umy / 2 + 1;
  if (!workspace_ || workspace_->mx != mx || workspace_->my != my) {
    workspace_.reset();  // free the old grid before allocating the new one
    // Checked once per grid size, not per frame (the budget reads /proc).
    require_memory(32.0 * points, "--dr", grid(), "use a larger --dr or --method exact");
    workspace_ = std::make_unique<Workspace>(mx, my);
  }
  Workspace& ws = *workspace_;
  const std::size_t real_size = ws.real_size;
  const std::size_t complex_size = ws.complex_size;
  FftwBuffer<double>& real = ws.real;
  FftwBuffer<fftw_complex>& work = ws.work;
  FftwBuffer<fftw_complex>& spec_n = ws.spec_n;
  FftwBuffer<fftw_complex>& spec_x = ws.spec_x;
  FftwBuffer<fftw_complex>& spec_y = ws.spec_y;
  const FftwPlan& forward = ws.forward;
  const FftwPlan& backward = ws.backward;

  std::vector<std::size_t> cell(frame.size());
  for (std::size_t i = 0; i < frame.size(); ++i) {
    const auto cx = std::min(
        umx - 1, static_cast<std::size_t>(std::lround(wrap(frame.position[i].x(), lx) / hx)) % umx);
    const auto cy = std::min(
        umy - 1, static_cast<std::size_t>(std::lround(wrap(frame.position[i].y(), ly) / hy)) % umy);
    cell[i] = cx * umy + cy;
  }
  auto transform = [&](auto value_of, FftwBuffer<fftw_complex>& spectrum) {
    std::fill(real.data(), real.data() + real_size, 0.0);
    for (std::size_t i = 0; i < frame.size(); ++i) real[cell[i]] += value_of(i);
    forward.execute_r2c(real.data(), spectrum.data());
  };
  transform([](std::size_t) { return 1.0; }, spec_n);
  transform([&](std::size_t i) { return velocity[i].x(); }, spec_x);
  transform([&](std::size_t i) { return velocity[i].y(); }, spec_y);

  // Self pairs sit at d = 0 in every correlation; they are subtracted there.
  double self_xx = 0.0;
  double self_yy = 0.0;
  double self_xy = 0.0;
  for (const auto& v : velocity) {
    self_xx += v.x() * v.x();
    self_yy += v.y() * v.y();
    self_xy += 2.0 * v.x() * v.y();
  }
  const double norm = 1.0 / static_cast<double>(real_size);
  const double r_max2 = r_max * r_max;
  const double r_min2 = r_min * r_min;
  const double inv_dr = 1.0 / dr;

  // Correlates spectra a and b (symmetrised: Re(conj(A) B) + Re(conj(B) A) when `symmetric`),
  // transforms back, and adds weight(dx, dy) * C(d) to `target` per bin over the half plane.
  enum class Weight { count, xx, yy, xy };
  auto correlate_and_bin = [&](FftwBuffer<fftw_complex>& a, FftwBuffer<fftw_complex>& b,
                               double self, Weight weight) {
    for (std::size_t q = 0; q < complex_size; ++q) {
      const double re = a[q][0] * b[q][0] + a[q][1] * b[q][1];  // Re(conj(A) B)
      work[q][0] = (weight == Weight::xy ? 2.0 : 1.0) * re;
      work[q][1] = 0.0;  // the even part only: C(d) + C(-d) over 2, what the binning needs
    }
    backward.execute();
    real[0] -= self / norm;
    for (std::size_t ix = 0; ix < umx; ++ix) {
      const long sx = ix <= umx / 2 ? static_cast<long>(ix) : static_cast<long>(ix) - mx;
      const double dx = static_cast<double>(sx) * hx;
      for (std::size_t iy = 0; iy < half_y; ++iy) {
        const double dy = static_cast<double>(iy) * hy;
        const double r2 = dx * dx + dy * dy;
        if (r2 >= r_max2 || r2 < r_min2) continue;
        // The half plane: d_y = 0 with d_x < 0 duplicates d_x > 0, likewise d_y = My/2.
        const bool edge = iy == 0 || (my % 2 == 0 && iy == umy / 2);
        if (edge && sx < 0) continue;
        double c = real[ix * umy + iy] * norm;
        if (weight == Weight::count) c = std::round(c);  // a whole number of ordered pairs
        // Unordered pairs: each appears at d and -d; on the edge lines the mirror image of d
        // was skipped above except for d itself (d = -d modulo the box), counted once.
        const bool self_mirror = edge && (sx == 0 || (mx % 2 == 0 && sx == mx / 2));
        const double pair_weight = self_mirror ? 0.5 : 1.0;
        const auto bin = std::min(bins - 1, static_cast<std::size_t>(std::sqrt(r2) * inv_dr));
        double w = 1.0;
        switch (weight) {
          case Weight::count:
            sums.pairs[bin] += pair_weight * c;
            continue;
          case Weight::xx:
            w = r2 > 0.0 ? dx * dx / r2 : 0.5;
            sums.par[bin] += pair_weight * w * c;
            sums.perp[bin] += pair_weight * (1.0 - w) * c;
            continue;
          case Weight::yy:
            w = r2 > 0.0 ? dy * dy / r2 : 0.5;
            sums.par[bin] += pair_weight * w * c;
            sums.perp[bin] += pair_weight * (1.0 - w) * c;
            continue;
          case Weight::xy:
            w = r2 > 0.0 ? dx * dy / r2 : 0.0;
            sums.par[bin] += pair_weight * w * c;
            sums.perp[bin] -= pair_weight * w * c;
            continue;
        }
      }
    }
  };
  correlate_and_bin(spec_n, spec_n, static_cast<double>(frame.size()), Weight::count);
  correlate_and_bin(spec_x, spec_x, self_xx, Weight::xx);
  correlate_and_bin(spec_y, spec_y, self_yy, Weight::yy);
  correlate_and_bin(spec_x, spec_y, self_xy, Weight::xy);
  return sums;
}

}  // namespace gran::analysis
