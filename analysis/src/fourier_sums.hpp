#pragma once
// What the direct Fourier sums over particles share (structure_factor.cpp,
// current_correlation.cpp): powers of exp(i q x) by repeated multiplication, and the velocities
// relative to the frame mean with the frame's temperature.

#include <Eigen/Core>
#include <cmath>
#include <cstddef>
#include <span>
#include <vector>

namespace gran::analysis::detail {

/// e^{i n q x} for n = 0 .. count - 1 by repeated multiplication (rounding grows like n eps,
/// below 1e-12 for the few thousand powers a box needs).
inline void powers(double q, double x, std::size_t count, std::vector<double>& re,
                   std::vector<double>& im) {
  re.resize(count);
  im.resize(count);
  const double c = std::cos(q * x);
  const double s = std::sin(q * x);
  double r = 1.0;
  double i = 0.0;
  for (std::size_t n = 0; n < count; ++n) {
    re[n] = r;
    im[n] = i;
    const double next = r * c - i * s;
    i = r * s + i * c;
    r = next;
  }
}

/// `velocity` into `out`, relative to its mean unless lab_frame; returns the frame's
/// temperature (1/2N) sum |v - V|^2 (mean always subtracted), m v0^2.
inline double prepare_velocities(std::span<const Eigen::Vector2d> velocity, bool lab_frame,
                                 std::vector<Eigen::Vector2d>& out) {
  Eigen::Vector2d mean = Eigen::Vector2d::Zero();
  for (const auto& v : velocity) mean += v;
  mean /= static_cast<double>(velocity.size());
  out.assign(velocity.begin(), velocity.end());
  double thermal = 0.0;
  for (auto& v : out) {
    thermal += (v - mean).squaredNorm();
    if (!lab_frame) v -= mean;
  }
  return thermal / (2.0 * static_cast<double>(velocity.size()));
}

}  // namespace gran::analysis::detail
