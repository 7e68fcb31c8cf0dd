#pragma once
// Trajectory propagation between events, as a compile-time policy of the engine, so the
// ballistic hot loop pays nothing for parabolas. What a policy provides is the concept
// MotionPolicy below; Ballistic (here) and Accelerated (accelerated_motion.hpp) satisfy it.
// Position at time t: r(t) = r + v (t - t0) + a (t - t0)^2 / 2, t0 = the particle's clock.

#include <algorithm>
#include <bit>
#include <cmath>
#include <concepts>
#include <cstdint>
#include <limits>
#include <type_traits>

#ifdef __SSE2__
#include <emmintrin.h>
#endif

namespace gran::sim {

inline constexpr double infinite_time = std::numeric_limits<double>::infinity();

/// Where a particle sits in the cell grid and through which wall it leaves its cell next
/// (set by the engine with each prediction), packed into 4 bytes so that a straight-flight
/// particle and its scheduled event fill one 64-byte cache line.
class CellPlace {
 public:
  static constexpr int max_cells_per_side = (1 << 15) - 1;

  [[nodiscard]] int column() const { return static_cast<int>(bits_ & mask); }
  [[nodiscard]] int row() const { return static_cast<int>((bits_ >> 15) & mask); }
  /// 0: the next crossing is through an x wall, 1: through a y wall.
  [[nodiscard]] int exit_axis() const { return static_cast<int>((bits_ >> 30) & 1U); }
  /// +1: through the upper wall, -1: the lower.
  [[nodiscard]] int exit_direction() const { return (bits_ >> 31) != 0U ? 1 : -1; }

  /// Column and row in [0, max_cells_per_side]; the exit is kept.
  void set_cell(int column, int row) {
    bits_ = (bits_ & ~(mask | mask << 15)) | static_cast<std::uint32_t>(column) |
            static_cast<std::uint32_t>(row) << 15;
  }
  /// Axis 0 or 1, direction -1 or +1.
  void set_exit(int axis, int direction) {
    bits_ = (bits_ & (mask | mask << 15)) | static_cast<std::uint32_t>(axis) << 30 |
            static_cast<std::uint32_t>(direction > 0) << 31;
  }

 private:
  static constexpr std::uint32_t mask = 0x7FFF;
  std::uint32_t bits_ = 0;
};

/// Result of a per-axis cell-wall exit computation.
struct AxisExit {
  double time = infinite_time;  ///< from now, sigma/v0; +infinity if never
  int direction = 0;            ///< -1 lower wall, +1 upper wall, 0 never
};

/// First contact of two disks on straight lines, in the form that does not cancel:
///   t = (r^2 - sigma^2) / (-b + sqrt(b^2 - v^2 (r^2 - sigma^2))),  b = dr.dv < 0.
/// A pair that already touches or overlaps by rounding and approaches collides now (t = 0).
/// +infinity if the pair is receding or misses, or - without computing the root - if the
/// contact cannot come before `horizon`: for c = r^2 - sigma^2 >= 0 the root is at least
/// c / (-2 b), so c >= -2 b horizon rules it out.
inline double ballistic_contact_time(double dx, double dy, double dvx, double dvy,
                                     double sigma_squared,
                                     double horizon = std::numeric_limits<double>::infinity()) {
  const double b = dx * dvx + dy * dvy;
  if (b >= 0.0) return infinite_time;
  const double c = dx * dx + dy * dy - sigma_squared;
  if (c >= -2.0 * b * horizon) return infinite_time;
  const double v2 = dvx * dvx + dvy * dvy;
  const double discriminant = b * b - v2 * c;
  if (discriminant <= 0.0) return infinite_time;
  const double t = c / (-b + std::sqrt(discriminant));
  return t > 0.0 ? t : 0.0;
}

/// a if `take_a`, else b, without a branch (compilers turn a ternary on doubles into a jump,
/// and the hot loops feed these selections coin-flip conditions).
inline double branchless_select(bool take_a, double a, double b) {
  const std::uint64_t keep_a = 0U - static_cast<std::uint64_t>(take_a);
  return std::bit_cast<double>((std::bit_cast<std::uint64_t>(a) & keep_a) |
                               (std::bit_cast<std::uint64_t>(b) & ~keep_a));
}

/// Exit of x(t) = x + v t from [lower, upper] (ballistic). A coordinate a rounding error
/// outside the wall it moves towards leaves now (t = 0). Branch-free.
inline AxisExit ballistic_cell_exit(double x, double v, double lower, double upper) {
  const bool up = v > 0.0;
  const double t = ((up ? upper : lower) - x) / v;  // +-inf or NaN for v = 0: not selected
  return {branchless_select(v != 0.0, std::max(t, 0.0), infinite_time),
          up ? +1 : (v < 0.0 ? -1 : 0)};
}

/// The first wall a straight flight crosses in its cell: time from now, axis (0 = x, 1 = y;
/// x on a tie) and direction.
struct CellCrossing {
  double time = infinite_time;
  int axis = 0;
  int direction = 0;
};

/// ballistic_first_exit with one axis at a time: the portable form, and the reference the
/// SSE2 form is tested against.
inline CellCrossing ballistic_first_exit_scalar(double x, double y, double vx, double vy,
                                                double lower_x, double upper_x, double lower_y,
                                                double upper_y) {
  const AxisExit ex = ballistic_cell_exit(x, vx, lower_x, upper_x);
  const AxisExit ey = ballistic_cell_exit(y, vy, lower_y, upper_y);
  return ex.time <= ey.time ? CellCrossing{ex.time, 0, ex.direction}
                            : CellCrossing{ey.time, 1, ey.direction};
}

#ifdef __SSE2__
inline CellCrossing ballistic_first_exit_sse2(double x, double y, double vx, double vy,
                                              double lower_x, double upper_x, double lower_y,
                                              double upper_y) {
  const __m128d zero = _mm_setzero_pd();
  const __m128d v = _mm_set_pd(vy, vx);  // lane 0 = x
  const __m128d up = _mm_cmpgt_pd(v, zero);
  const __m128d down = _mm_cmplt_pd(v, zero);
  const __m128d wall = _mm_or_pd(_mm_and_pd(up, _mm_set_pd(upper_y, upper_x)),
                                 _mm_andnot_pd(up, _mm_set_pd(lower_y, lower_x)));
  const __m128d t = _mm_max_pd(_mm_div_pd(_mm_sub_pd(wall, _mm_set_pd(y, x)), v), zero);
  const __m128d moving = _mm_or_pd(up, down);  // v = 0 never leaves: +infinity
  const __m128d exit =
      _mm_or_pd(_mm_and_pd(moving, t), _mm_andnot_pd(moving, _mm_set1_pd(infinite_time)));
  const double tx = _mm_cvtsd_f64(exit);
  const double ty = _mm_cvtsd_f64(_mm_unpackhi_pd(exit, exit));
  const int axis = tx <= ty ? 0 : 1;
  const int direction = ((_mm_movemask_pd(up) >> axis) & 1) - ((_mm_movemask_pd(down) >> axis) & 1);
  return {std::min(tx, ty), axis, direction};
}
#endif

/// The first wall a straight flight from (x, y) with velocity (vx, vy) crosses in the cell
/// [lower_x, upper_x] x [lower_y, upper_y] (times as ballistic_cell_exit). Both axes in one
/// pair of SSE2 lanes, without branches, where available: the event loop calls this for every
/// prediction and crossing.
inline CellCrossing ballistic_first_exit(double x, double y, double vx, double vy, double lower_x,
                                         double upper_x, double lower_y, double upper_y) {
#ifdef __SSE2__
  return ballistic_first_exit_sse2(x, y, vx, vy, lower_x, upper_x, lower_y, upper_y);
#else
  return ballistic_first_exit_scalar(x, y, vx, vy, lower_x, upper_x, lower_y, upper_y);
#endif
}

/// What the engine needs of a motion policy P:
///   P::Particle        the hot per-particle record: position x, y and velocity vx, vy at its
///                      local clock t, a change counter, its CellPlace `cell`;
///   P::accelerated     true if particles carry constant accelerations (a compile-time bool);
///   P::partial_rescan_on_crossing
///                      true if, after a cell crossing, scanning only the newly adjacent cells
///                      is enough (the stored collision candidate is kept); needs candidates
///                      predicted without a horizon (a compile-time bool);
///   P::advance(p, t)   brings p to time t >= p.t;
///   P::x_at(p, t), y_at, vx_at, vy_at
///                      one coordinate of the position or velocity at time t, leaving p as is;
///   P::ax(p), ay(p)    the constant acceleration (0 for straight flights);
///   P::contact_time(dx, dy, dvx, dvy, dax, day, sigma, horizon)
///                      the first approaching contact of a pair in [0, horizon] counted from
///                      now, +infinity if none; d = partner minus particle, at now (a contact
///                      after horizon may be reported or not);
///   P::cell_exit(x, v, a, lower, upper)
///                      when (from now) and through which wall a coordinate moving with
///                      velocity v and acceleration a leaves [lower, upper].
template <class P>
concept MotionPolicy = requires(typename P::Particle& p, const typename P::Particle& q, double d) {
  { q.x } -> std::convertible_to<double>;
  { q.y } -> std::convertible_to<double>;
  { q.vx } -> std::convertible_to<double>;
  { q.vy } -> std::convertible_to<double>;
  { q.t } -> std::convertible_to<double>;
  { q.counter } -> std::convertible_to<std::uint32_t>;
  { q.cell } -> std::convertible_to<CellPlace>;
  typename std::bool_constant<P::accelerated>;  // compile-time constants
  typename std::bool_constant<P::partial_rescan_on_crossing>;
  { P::advance(p, d) } -> std::same_as<void>;
  { P::x_at(q, d) } -> std::same_as<double>;
  { P::y_at(q, d) } -> std::same_as<double>;
  { P::vx_at(q, d) } -> std::same_as<double>;
  { P::vy_at(q, d) } -> std::same_as<double>;
  { P::ax(q) } -> std::same_as<double>;
  { P::ay(q) } -> std::same_as<double>;
  { P::contact_time(d, d, d, d, d, d, d, d) } -> std::same_as<double>;
  { P::cell_exit(d, d, d, d, d) } -> std::same_as<AxisExit>;
};

/// Straight flights (no forcing, white noise, Boltzmann bath).
struct Ballistic {
  /// 48 bytes: the state one event touches (the engine appends its event, 16 bytes).
  struct Particle {
    double x, y;            ///< position at t, sigma (unwrapped within the cell grid)
    double vx, vy;          ///< velocity, v0
    double t;               ///< local clock, sigma/v0
    std::uint32_t counter;  ///< velocity changes since the frame; invalidates events
    CellPlace cell;
  };
  static constexpr bool accelerated = false;
  static constexpr bool partial_rescan_on_crossing = true;

  static void advance(Particle& p, double t) {
    const double dt = t - p.t;
    p.x += p.vx * dt;
    p.y += p.vy * dt;
    p.t = t;
  }
  static double x_at(const Particle& p, double t) { return p.x + p.vx * (t - p.t); }
  static double y_at(const Particle& p, double t) { return p.y + p.vy * (t - p.t); }
  static double vx_at(const Particle& p, double /*t*/) { return p.vx; }
  static double vy_at(const Particle& p, double /*t*/) { return p.vy; }
  static double ax(const Particle& /*p*/) { return 0.0; }
  static double ay(const Particle& /*p*/) { return 0.0; }

  static double contact_time(double dx, double dy, double dvx, double dvy, double /*dax*/,
                             double /*day*/, double sigma, double horizon) {
    return ballistic_contact_time(dx, dy, dvx, dvy, sigma * sigma, horizon);
  }
  static AxisExit cell_exit(double x, double v, double /*a*/, double lower, double upper) {
    return ballistic_cell_exit(x, v, lower, upper);
  }
};
static_assert(MotionPolicy<Ballistic>);

}  // namespace gran::sim
