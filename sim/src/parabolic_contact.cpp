#include "gran/sim/parabolic_contact.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <limits>

namespace gran::sim {
namespace {

constexpr double infinity = std::numeric_limits<double>::infinity();
constexpr double epsilon = std::numeric_limits<double>::epsilon();

/// The squared-distance function of a pair on parabolas, f(t) = |p(t)|^2 - sigma^2 with
/// p(t) = r + v t + h t^2 (h = da / 2), and its first two derivatives, each evaluated from p
/// directly rather than from expanded coefficients (no cancellation near contact).
struct SeparationFunction {
  Eigen::Vector2d r;
  Eigen::Vector2d v;
  Eigen::Vector2d h;
  double sigma2;

  Eigen::Vector2d p(double t) const { return r + t * (v + t * h); }
  Eigen::Vector2d dp(double t) const { return v + (2.0 * t) * h; }
  double f(double t) const { return p(t).squaredNorm() - sigma2; }
  double df(double t) const { return 2.0 * p(t).dot(dp(t)); }
  double d2f(double t) const { return 2.0 * (dp(t).squaredNorm() + 2.0 * p(t).dot(h)); }
};

/// A root of g in [lo, hi], given that g(lo) = g_lo and g(hi) = g_hi have opposite signs (or
/// g_hi = 0).
/// Safeguarded Newton (rtsafe): a Newton step that leaves the bracket or does not halve the
/// step is replaced by bisection. The point returned has the sign of g_lo or is an exact zero,
/// so for the separation function (g_lo > 0) it is never an overlapping configuration.
template <class G, class DG>
double bracketed_root(const G& g, const DG& dg, double lo, double hi, double g_lo, double g_hi) {
  const bool lo_positive = g_lo > 0.0;
  // Start from the secant point of the bracket (the root itself for a nearly linear piece).
  double t = lo + (hi - lo) * (g_lo / (g_lo - g_hi));
  if (!(t > lo && t < hi)) t = 0.5 * (lo + hi);
  double step_old = hi - lo;
  double step = step_old;
  for (int iteration = 0; iteration < 200; ++iteration) {
    const double gt = g(t);
    if (gt == 0.0) return t;
    if ((gt > 0.0) == lo_positive) {
      lo = t;
    } else {
      hi = t;
    }
    const double tolerance = 2.0 * epsilon * std::max(std::abs(lo), std::abs(hi));
    if (hi - lo <= tolerance) return lo;
    const double slope = dg(t);
    double next = t - gt / slope;
    if (!(next > lo && next < hi) || std::abs(2.0 * gt) > std::abs(step_old * slope)) {
      step_old = step;
      step = 0.5 * (hi - lo);
      next = lo + step;
    } else {
      step_old = step;
      step = next - t;
    }
    if (std::abs(step) <= tolerance) {
      // Newton has converged from one side: walk back towards lo in doubling steps until the
      // sign of g_lo is found, which collapses the bracket to a few ulps.
      double back = tolerance;
      for (;;) {
        const double probe = std::max(lo, next - back);
        if (probe == lo) return lo;
        const double gp = g(probe);
        if (gp == 0.0 || (gp > 0.0) == lo_positive) return probe;
        back *= 2.0;
      }
    }
    t = next;
  }
  return lo;
}

/// Real roots of A t^2 + B t + C in (0, limit), ascending, by the stable closed form.
/// Returns how many were written to roots.
std::size_t quadratic_roots_in(double A, double B, double C, double limit,
                               std::array<double, 2>& roots) {
  std::array<double, 2> candidates{};
  std::size_t n = 0;
  if (A == 0.0) {
    if (B != 0.0) candidates[n++] = -C / B;
  } else {
    const double discriminant = B * B - 4.0 * A * C;
    if (discriminant > 0.0) {
      const double q = -0.5 * (B + std::copysign(std::sqrt(discriminant), B));
      candidates[n++] = q / A;
      if (q != 0.0) candidates[n++] = C / q;
    }
  }
  if (n == 2 && candidates[1] < candidates[0]) std::swap(candidates[0], candidates[1]);
  std::size_t kept = 0;
  for (std::size_t k = 0; k < n; ++k) {
    if (candidates[k] > 0.0 && candidates[k] < limit) roots[kept++] = candidates[k];
  }
  return kept;
}

double ballistic_contact_time(const Eigen::Vector2d& dr, const Eigen::Vector2d& dv, double sigma,
                              double horizon) {
  const double c = dr.squaredNorm() - sigma * sigma;
  const double b = dr.dot(dv);
  if (c <= 0.0) return b < 0.0 ? 0.0 : infinity;
  if (b >= 0.0) return infinity;
  const double discriminant = b * b - dv.squaredNorm() * c;
  if (discriminant < 0.0) return infinity;
  const double t = c / (-b + std::sqrt(discriminant));
  return t <= horizon ? t : infinity;
}

/// Fujiwara's bound on the moduli of the roots of the quartic |p(t)|^2 - sigma^2: no contact
/// can happen later than this.
double root_bound(const SeparationFunction& s) {
  const double c4 = s.h.squaredNorm();
  const double c3 = 2.0 * s.v.dot(s.h);
  const double c2 = s.v.squaredNorm() + 2.0 * s.r.dot(s.h);
  const double c1 = 2.0 * s.r.dot(s.v);
  const double c0 = s.r.squaredNorm() - s.sigma2;
  const double bound =
      std::max({std::abs(c3 / c4), std::sqrt(std::abs(c2 / c4)), std::cbrt(std::abs(c1 / c4)),
                std::sqrt(std::sqrt(std::abs(c0 / (2.0 * c4))))});
  return 2.0 * bound;
}

/// Values of f and f' at one end of a piece.
struct Sample {
  double t;
  double f;  ///< exactly 0 when within the contact tolerance ("touching")
  double df;
};

/// What counts as touching and as approaching. Right after a collision |f(0)| is rounding
/// noise, and the sign of f' must agree with the engine's own approach test; without these
/// bands a separating pair would be "found" colliding again a few ulps later, over and over.
struct Tolerances {
  double f;   ///< |f| <= this is contact: 1e-10 sigma^2, a gap of 5e-11 sigma
  double df;  ///< f' < -this is clearly approaching: 1e-10 of the relative-speed scale
};

/// Searches one piece [a, b] on which f' is monotone (f is convex or concave throughout) for
/// the first approach-contact. Returns +infinity if there is none in the piece.
double contact_in_piece(const SeparationFunction& s, const Sample& a, const Sample& b,
                        const Tolerances& tolerance) {
  const auto f = [&s](double t) { return s.f(t); };
  const auto df = [&s](double t) { return s.df(t); };
  const auto d2f = [&s](double t) { return s.d2f(t); };
  if (a.f <= 0.0) {
    // Touching at a (in practice t = 0 just after a collision): colliding now only if clearly
    // approaching.
    if (a.df < -tolerance.df) return a.t;
    if (b.df >= -tolerance.df) return infinity;  // never clearly approaching in this piece
    double from = a.t;
    if (a.df > 0.0) {
      // Concave, with a maximum of f inside: the disks part (or not) and come back.
      const double top = bracketed_root(df, d2f, a.t, b.t, a.df, b.df);
      const double f_top = s.f(top);
      if (f_top > tolerance.f) {
        return b.f <= 0.0 ? bracketed_root(f, df, top, b.t, f_top, b.f) : infinity;
      }
      from = top;
    }
    // Still touching and pushed together by the accelerations: collide when the approach
    // becomes clear (the overlap by then is second order, ~ tolerance.df^2 / f'').
    const auto shifted = [&s, &tolerance](double t) { return s.df(t) + tolerance.df; };
    return bracketed_root(shifted, d2f, from, b.t, shifted(from), b.df + tolerance.df);
  }
  // f(a) > 0. A sign change means exactly one crossing in the piece (convex or concave).
  if (b.f <= 0.0) return bracketed_root(f, df, a.t, b.t, a.f, b.f);
  // Both ends apart: a contact needs a minimum of f inside the piece that reaches zero.
  if (!(a.df < 0.0 && b.df > 0.0)) return infinity;
  // f is convex here, so it lies above both end tangents; their crossing bounds f from below.
  // The margin covers rounding in f: when in doubt the minimum is located.
  const double width = b.t - a.t;
  const double x = (b.f - a.f - b.df * width) / (a.df - b.df);
  const double lower_bound = a.f + a.df * std::clamp(x, 0.0, width);
  const double margin = 64.0 * epsilon * (s.sigma2 + s.r.squaredNorm());
  if (lower_bound > margin) return infinity;
  const double bottom = bracketed_root(df, d2f, a.t, b.t, a.df, b.df);
  const double f_bottom = s.f(bottom);
  if (f_bottom > 0.0) return infinity;
  return bracketed_root(f, df, a.t, bottom, a.f, f_bottom);
}

}  // namespace

double first_contact_time_accelerated(const Eigen::Vector2d& dr, const Eigen::Vector2d& dv,
                                      const Eigen::Vector2d& da, double sigma, double horizon) {
  const SeparationFunction s{dr, dv, 0.5 * da, sigma * sigma};
  const double c4 = s.h.squaredNorm();
  if (c4 == 0.0) return ballistic_contact_time(dr, dv, sigma, horizon);
  if (!(horizon >= 0.0)) return infinity;
  const double limit = std::isfinite(horizon) ? horizon : root_bound(s);

  // Cheap rejection: |p(t)| >= |dr + dv t| - |h| t^2 >= (closest approach of the straight
  // part over [0, limit]) - |h| limit^2. The relative margin keeps rounding in the bound from
  // rejecting a real contact.
  const double speed2 = dv.squaredNorm();
  const double closest_time = speed2 > 0.0 ? std::clamp(-dr.dot(dv) / speed2, 0.0, limit) : 0.0;
  const double closest = (dr + closest_time * dv).norm();
  const double bend = std::sqrt(c4) * limit * limit;
  if (closest - bend > sigma * (1.0 + 1e-12) + 1e-12 * (closest + bend)) return infinity;

  // Roots of f''(t) = 12 c4 t^2 + 6 c3 t + 2 c2 split [0, limit] into pieces where f' is
  // monotone.
  const double c3 = 2.0 * s.v.dot(s.h);
  const double c2 = s.v.squaredNorm() + 2.0 * s.r.dot(s.h);
  std::array<double, 2> inflections{};
  const std::size_t n = quadratic_roots_in(6.0 * c4, 3.0 * c3, c2, limit, inflections);

  std::array<double, 4> ends{};
  std::size_t count = 0;
  ends[count++] = 0.0;
  for (std::size_t k = 0; k < n; ++k) ends[count++] = inflections[k];
  ends[count++] = limit;

  const Tolerances tolerance{
      1e-10 * s.sigma2, 1e-10 * sigma * (std::sqrt(speed2) + std::sqrt(da.squaredNorm()) * limit)};
  const auto sample = [&s, &tolerance](double t) {
    const double f = s.f(t);
    return Sample{t, std::abs(f) <= tolerance.f ? 0.0 : f, s.df(t)};
  };
  Sample a = sample(0.0);
  for (std::size_t k = 1; k < count; ++k) {
    const Sample b = sample(ends[k]);
    const double t = contact_in_piece(s, a, b, tolerance);
    if (t <= limit) return t;
    a = b;
  }
  return infinity;
}

double wall_exit_time(double s, double u, double b) {
  if (s <= 0.0 && (u < 0.0 || (u == 0.0 && b < 0.0))) return 0.0;
  if (b == 0.0) return (u < 0.0) ? -s / u : infinity;
  const double discriminant = u * u - 2.0 * b * s;
  if (discriminant < 0.0) return infinity;
  // The outward root is the one where s'(t) = u + b t = -sqrt(discriminant); each branch is
  // the cancellation-free form of (-u - sqrt(discriminant)) / b.
  const double root = std::sqrt(discriminant);
  const double t = (u < 0.0) ? 2.0 * s / (root - u) : -(u + root) / b;
  if (t >= 0.0) return t;
  return infinity;
}

CellExit cell_exit(double x, double v, double a, double lower, double upper) {
  const double down = wall_exit_time(x - lower, v, a);
  const double up = wall_exit_time(upper - x, -v, -a);
  if (down == infinity && up == infinity) return {infinity, 0};
  return down <= up ? CellExit{down, -1} : CellExit{up, +1};
}

double max_displacement(double speed, double accel, double time) {
  return time * (speed + 0.5 * accel * time);
}

double min_travel_time(double speed, double accel, double distance) {
  if (distance <= 0.0) return 0.0;
  const double denominator = speed + std::sqrt(speed * speed + 2.0 * accel * distance);
  return denominator > 0.0 ? 2.0 * distance / denominator : infinity;
}

}  // namespace gran::sim
