// Contact times of disks on parabolas (accelerated heat bath) and the cell-wall exit times,
// against hand results and against brute-force fine time stepping on many random pairs.

#include <gtest/gtest.h>

#include <cmath>
#include <iomanip>
#include <limits>
#include <random>

#include "gran/sim/parabolic_contact.hpp"

namespace {

using Eigen::Vector2d;
using gran::sim::cell_exit;
using gran::sim::first_contact_time_accelerated;
using gran::sim::max_displacement;
using gran::sim::min_travel_time;
using gran::sim::wall_exit_time;

constexpr double inf = std::numeric_limits<double>::infinity();

// ---------------------------------------------------------------------------------------------
// Hand results

TEST(ParabolicContact, HeadOnBallistic) {
  EXPECT_DOUBLE_EQ(first_contact_time_accelerated({2, 0}, {-1, 0}, {0, 0}, 1.0, 10.0), 1.0);
  EXPECT_EQ(first_contact_time_accelerated({2, 0}, {-1, 0}, {0, 0}, 1.0, 0.5), inf);
  EXPECT_EQ(first_contact_time_accelerated({2, 0}, {1, 0}, {0, 0}, 1.0, 10.0), inf);
}

TEST(ParabolicContact, HeadOnFromRestUnderAcceleration) {
  // |dr(t)| = 2 - t^2: contact at t = 1.
  EXPECT_NEAR(first_contact_time_accelerated({2, 0}, {0, 0}, {-2, 0}, 1.0, 10.0), 1.0, 1e-14);
}

TEST(ParabolicContact, SeparatingPairTurnedBackByAcceleration) {
  // |dr(t)| = 2 + t - t^2/2 = 1 at t = 1 + sqrt(3).
  const double expected = 1.0 + std::sqrt(3.0);
  EXPECT_NEAR(first_contact_time_accelerated({2, 0}, {1, 0}, {-1, 0}, 1.0, 10.0), expected, 1e-13);
  EXPECT_EQ(first_contact_time_accelerated({2, 0}, {1, 0}, {-1, 0}, 1.0, 2.0), inf);
}

TEST(ParabolicContact, AlreadyInContact) {
  // Overlapping by rounding and approaching: collide now.
  EXPECT_EQ(first_contact_time_accelerated({1.0 - 1e-15, 0}, {-1, 0}, {0.1, 0}, 1.0, 10.0), 0.0);
  // Exactly touching with zero relative velocity, accelerated together: collide as soon as
  // the approach is clear of rounding (|f'| = 2t > 1e-10 a t: t ~ 1e-9), overlapping by ~t^2.
  const double resting = first_contact_time_accelerated({1, 0}, {0, 0}, {-1, 0}, 1.0, 10.0);
  EXPECT_GT(resting, 0.0);
  EXPECT_LT(resting, 1e-8);
  // Touching, moving apart tangentially, pulled together: not a spurious t ~ 1e-16 (the
  // engine would find the pair separating and ask again forever).
  const double pulled = first_contact_time_accelerated(
      {-0.19538470875198755, 0.98072667730917829}, {0.51691158401699089, 0.14705477862881428},
      {-0.094686048107111564, -1.6961102803215971}, 1.0, 0.5462291213915611);
  EXPECT_GT(pulled, 1e-3);
  // Just collided (overlap by rounding) and separating, pulled back: the next contact, when
  // 1 - 1e-15 + t - 2 t^2 = 1 again, at t ~ 0.5 - not a spurious t ~ 1e-15.
  const double t = first_contact_time_accelerated({1.0 - 1e-15, 0}, {1, 0}, {-4, 0}, 1.0, 10.0);
  EXPECT_NEAR(t, 0.5, 1e-12);
  // Separating with no acceleration: never again.
  EXPECT_EQ(first_contact_time_accelerated({1.0 - 1e-15, 0}, {1, 0}, {0, 0}, 1.0, 10.0), inf);
}

TEST(ParabolicContact, GrazingUnderAcceleration) {
  // dr(t) = (x(t), y) with x(t) = -5 + t + 0.05 t^2, which is zero at t0 = 10 (sqrt(2) - 1).
  const double t0 = 10.0 * (std::sqrt(2.0) - 1.0);
  // Passing at y = 1 - 1e-6 the disks overlap for |x| < ~1.4e-3, i.e. from t0 - ~1e-3.
  const double inside = first_contact_time_accelerated({-5, 1 - 1e-6}, {1, 0}, {0.1, 0}, 1.0, 10.0);
  // They first touch where x(t) = -sqrt(1 - y^2): 0.05 t^2 + t - 5 + w = 0.
  const double w = std::sqrt(1.0 - (1 - 1e-6) * (1 - 1e-6));
  EXPECT_NEAR(inside, (-1.0 + std::sqrt(1.0 + 0.2 * (5.0 - w))) / 0.1, 1e-11);
  EXPECT_LT(inside, t0 - 1e-3);
  // Passing at y = 1 + 1e-6 they miss.
  EXPECT_EQ(first_contact_time_accelerated({-5, 1 + 1e-6}, {1, 0}, {0.1, 0}, 1.0, 10.0), inf);
  // Exactly grazing (zero depth): either no contact or the touching time; never an overlap.
  const double touch = first_contact_time_accelerated({-5, 1}, {1, 0}, {0.1, 0}, 1.0, 10.0);
  if (touch != inf) {
    EXPECT_NEAR(touch, t0, 1e-6);
  }
}

TEST(ParabolicContact, InfiniteHorizonUsesRootBound) {
  const double expected = 1.0 + std::sqrt(3.0);
  EXPECT_NEAR(first_contact_time_accelerated({2, 0}, {1, 0}, {-1, 0}, 1.0, inf), expected, 1e-13);
  EXPECT_EQ(first_contact_time_accelerated({2, 0}, {1, 0}, {1, 0}, 1.0, inf), inf);
}

TEST(ParabolicContact, TinyAccelerationMatchesBallisticStableRoot) {
  const Vector2d dr{3.0, 0.4};
  const Vector2d dv{-1.3, 0.1};
  const double ballistic = first_contact_time_accelerated(dr, dv, {0, 0}, 1.0, 100.0);
  const double b = dr.dot(dv);
  const double c = dr.squaredNorm() - 1.0;
  const double by_hand = c / (-b + std::sqrt(b * b - dv.squaredNorm() * c));
  EXPECT_DOUBLE_EQ(ballistic, by_hand);
  // The displacement from a = 1e-12 over t ~ 2 is ~ 2e-12; the time shifts by about that.
  const double accelerated = first_contact_time_accelerated(dr, dv, {1e-12, -1e-12}, 1.0, 100.0);
  EXPECT_NEAR(accelerated, ballistic, 1e-11);
}

// ---------------------------------------------------------------------------------------------
// Cell walls and displacement bounds

TEST(WallExit, BallisticAndAccelerated) {
  EXPECT_DOUBLE_EQ(wall_exit_time(2.0, -1.0, 0.0), 2.0);
  EXPECT_EQ(wall_exit_time(2.0, 1.0, 0.0), inf);
  // s = 2 + t - t^2/2 = 0 at t = 1 + sqrt(5).
  EXPECT_DOUBLE_EQ(wall_exit_time(2.0, 1.0, -1.0), 1.0 + std::sqrt(5.0));
  // Accelerated inwards, moving out: leaves if it gets there, 2 - 2t + t^2/2 = 0 at t = 2.
  EXPECT_NEAR(wall_exit_time(2.0, -2.0, 1.0), 2.0, 1e-7);  // a double root
  EXPECT_EQ(wall_exit_time(2.0, -1.0, 1.0), inf);          // turned back first
  // On the wall, moving out: now. A rounding error outside, moving in: not sent back.
  EXPECT_EQ(wall_exit_time(0.0, -1.0, 0.0), 0.0);
  EXPECT_EQ(wall_exit_time(-1e-15, 1.0, 0.0), inf);
  EXPECT_NEAR(wall_exit_time(-1e-15, 1.0, -1.0), 2.0, 1e-14);
}

TEST(WallExit, StableFormForTinyAcceleration) {
  // With b -> 0 the cancellation-free branch must reproduce the ballistic -s/u.
  EXPECT_NEAR(wall_exit_time(0.3, -2.0, 1e-14), 0.15, 1e-15);
  EXPECT_NEAR(wall_exit_time(0.3, -2.0, -1e-14), 0.15, 1e-15);
}

TEST(CellExit, PicksTheEarlierWall) {
  auto exit = cell_exit(0.5, 1.0, 0.0, 0.0, 2.0);
  EXPECT_DOUBLE_EQ(exit.time, 1.5);
  EXPECT_EQ(exit.direction, +1);
  exit = cell_exit(0.5, 1.0, -4.0, 0.0, 2.0);                   // turned back to the lower wall
  EXPECT_NEAR(exit.time, (1.0 + std::sqrt(5.0)) / 4.0, 1e-15);  // 0.5 + t - 2 t^2 = 0
  EXPECT_EQ(exit.direction, -1);
  exit = cell_exit(0.5, 0.0, 0.0, 0.0, 2.0);
  EXPECT_EQ(exit.time, inf);
  EXPECT_EQ(exit.direction, 0);
}

TEST(DisplacementBound, InverseOfEachOther) {
  EXPECT_DOUBLE_EQ(max_displacement(2.0, 4.0, 0.5), 1.5);
  EXPECT_NEAR(min_travel_time(2.0, 4.0, 1.5), 0.5, 1e-15);
  EXPECT_NEAR(min_travel_time(2.0, 0.0, 1.5), 0.75, 1e-15);
  EXPECT_NEAR(min_travel_time(0.0, 2.0, 1.0), 1.0, 1e-15);
  EXPECT_EQ(min_travel_time(0.0, 0.0, 1.0), inf);
}

// ---------------------------------------------------------------------------------------------
// Brute force

struct Pair {
  Vector2d dr, dv, da;
  double horizon;
  double known_overlap_time = -1.0;  ///< a time at which the pair overlaps, if constructed so
  bool just_collided = false;
};

Vector2d position(const Pair& p, double t) {
  return p.dr + p.dv * t + 0.5 * p.da * t * t;
}
double gap(const Pair& p, double t) {
  return position(p, t).squaredNorm() - 1.0;
}
double gap_rate(const Pair& p, double t) {
  return 2.0 * position(p, t).dot(p.dv + p.da * t);
}

class PairFactory {
 public:
  explicit PairFactory(std::uint64_t seed) : rng_(seed) {}

  Vector2d direction() {
    const double phi = uniform(0.0, 2.0 * M_PI);
    return {std::cos(phi), std::sin(phi)};
  }
  double uniform(double a, double b) { return std::uniform_real_distribution<double>(a, b)(rng_); }
  double log_uniform(double lo, double hi) { return std::pow(10.0, uniform(lo, hi)); }
  double sign() { return uniform(0.0, 1.0) < 0.5 ? -1.0 : 1.0; }

  /// Random positions 1-4 sigma apart, Gaussian velocities, accelerations from 1e-10 to 1e4;
  /// the horizon shrinks with the acceleration so that the brute-force grid resolves the motion.
  Pair generic() {
    Pair p;
    p.dr = direction() * uniform(1.0 + 1e-9, 4.0);
    p.dv = Vector2d{normal_(rng_), normal_(rng_)} * log_uniform(-1.0, 1.0);
    const double a = log_uniform(-10.0, 4.0);
    p.da = direction() * a;
    p.horizon = uniform(0.5, 5.0) / std::max(1.0, std::sqrt(a));
    return p;
  }

  /// A pass at time t_c at relative distance 1 + delta, |delta| from 1e-12 to 1e-3, nearly
  /// tangential (normal speed from 0 to 1e-2): the near-grazing cases.
  Pair grazing() {
    for (;;) {
      Pair p;
      p.horizon = uniform(0.5, 5.0);
      const double tc = uniform(0.1, 0.9) * p.horizon;
      const Vector2d n = direction();
      const Vector2d tangent{-n.y(), n.x()};
      const double delta = sign() * log_uniform(-12.0, -3.0);
      const double normal_speed = uniform(0.0, 1.0) < 0.2 ? 0.0 : sign() * log_uniform(-8, -2);
      const Vector2d w = tangent * uniform(0.1, 3.0) + n * normal_speed;
      p.da = direction() * log_uniform(-3.0, 2.0);
      const Vector2d pc = n * (1.0 + delta);
      p.dv = w - p.da * tc;
      p.dr = pc - w * tc + 0.5 * p.da * tc * tc;
      if (p.dr.norm() <= 1.0) continue;  // starts overlapping: not this category
      if (gap(p, tc) < 0.0) p.known_overlap_time = tc;
      return p;
    }
  }

  /// Right after a collision: in contact to rounding, separating, pulled back by acceleration.
  Pair just_collided() {
    Pair p;
    const Vector2d n = direction();
    const Vector2d tangent{-n.y(), n.x()};
    p.dr = n * (1.0 + uniform(-1.0, 1.0) * 1e-15);
    p.dv = n * uniform(0.01, 2.0) + tangent * uniform(-2.0, 2.0);
    p.da = -n * log_uniform(-2.0, 2.0) + tangent * uniform(-1.0, 1.0);
    p.horizon = 5.0;
    p.just_collided = true;
    return p;
  }

 private:
  std::mt19937_64 rng_;
  std::normal_distribution<double> normal_{0.0, 1.0};
};

/// The brute-force reference: the first grid time (grid of `steps` intervals over the horizon)
/// at which the pair overlaps while its gap shrinks. Returns -1 if none.
double brute_force_first_overlap(const Pair& p, int steps) {
  double previous = gap(p, 0.0);
  if (previous < 0.0 && gap_rate(p, 0.0) < 0.0) return 0.0;
  for (int k = 1; k <= steps; ++k) {
    const double t = p.horizon * k / steps;
    const double g = gap(p, t);
    if (g < 0.0 && g < previous) return t;
    previous = g;
  }
  return -1.0;
}

/// Bisection between the last non-overlapping grid point and the first overlapping one.
double refine(const Pair& p, double lo, double hi) {
  for (int i = 0; i < 200 && hi - lo > 1e-15 * hi; ++i) {
    const double mid = 0.5 * (lo + hi);
    (gap(p, mid) < 0.0 ? hi : lo) = mid;
  }
  return 0.5 * (lo + hi);
}

TEST(ParabolicContactBruteForce, NeverMissesAndAgreesOnManyRandomPairs) {
  // 120000 pairs: 60 % generic, 30 % near-grazing, 10 % just collided. Each is stepped on a
  // grid of 2000 intervals. Checks:
  //  - no miss: if the grid sees an overlap at t_k, the contact time is <= t_k; if the pair was
  //    constructed to overlap at t_c, the contact time is <= t_c (grid-independent, catches the
  //    short overlaps of near-grazing passes);
  //  - every reported contact is real: at the reported time the disks touch (gap <= 1e-9,
  //    well above the residual even for passes as shallow as 1e-12) without overlapping
  //    (gap >= 0 up to the rounding of this evaluation) and are not separating;
  //  - times agree with the bisected brute-force crossing within 1e-7 (1 + t) (the root of a
  //    near-double crossing is only determined to ~sqrt(epsilon) in relative terms), or are
  //    earlier: a real contact (checked as above) in an overlap too short for the grid;
  //  - a pair that just collided is never reported colliding again at once (t > 1e-6; the
  //    smallest return time for these parameters is ~2e-4).
  PairFactory factory(20261212);
  constexpr int pairs = 120000;
  constexpr int steps = 2000;
  int contacts = 0;
  int grid_missed_but_real = 0;
  int grazing_overlaps = 0;
  int failures = 0;
  for (int i = 0; i < pairs; ++i) {
    const int kind = i % 10;
    const Pair p = kind < 6   ? factory.generic()
                   : kind < 9 ? factory.grazing()
                              : factory.just_collided();
    const double t = first_contact_time_accelerated(p.dr, p.dv, p.da, 1.0, p.horizon);
    const double grid = brute_force_first_overlap(p, steps);
    bool ok = true;
    if (grid >= 0.0 && !(t <= grid)) ok = false;
    if (p.known_overlap_time >= 0.0) {
      ++grazing_overlaps;
      if (!(t <= p.known_overlap_time)) ok = false;
    }
    if (t != inf) {
      ++contacts;
      ok = ok && t >= 0.0 && t <= p.horizon;
      const double g = gap(p, t);
      const double speed = (p.dv + p.da * t).norm() + 1.0;
      // This evaluation of the gap rounds differently from the solver's; both are off by a few
      // ulps of the largest term of dr + dv t + da t^2 / 2.
      const double terms = p.dr.norm() + p.dv.norm() * t + 0.5 * p.da.norm() * t * t;
      const double rounding = 16.0 * std::numeric_limits<double>::epsilon() * terms * terms;
      ok = ok && g >= -rounding && g <= 1e-9 + rounding && gap_rate(p, t) <= 1e-7 * speed;
      if (grid > 0.0) {
        const double reference = refine(p, std::max(0.0, grid - p.horizon / steps), grid);
        const double tolerance = 1e-7 * (1.0 + reference);
        ok = ok && t <= reference + tolerance;
        if (t < reference - tolerance) ++grid_missed_but_real;
      } else if (grid < 0.0) {
        ++grid_missed_but_real;
      }
    }
    if (p.just_collided && !(t > 1e-6)) ok = false;
    if (!ok) {
      ++failures;
      if (failures <= 5) {
        ADD_FAILURE() << "pair " << i << ": dr = (" << p.dr.transpose() << "), dv = ("
                      << std::setprecision(17) << p.dv.transpose() << "), da = ("
                      << p.da.transpose() << "), horizon = " << p.horizon << ": contact " << t
                      << ", grid " << grid << ", known overlap at " << p.known_overlap_time
                      << ", gap " << gap(p, t) << ", rate " << gap_rate(p, t) << ", reference "
                      << refine(p, std::max(0.0, grid - p.horizon / steps), grid);
      }
    }
  }
  EXPECT_EQ(failures, 0);
  // The sample must actually exercise contacts, including short overlaps the grid misses.
  EXPECT_GT(contacts, pairs / 4);
  EXPECT_GT(grazing_overlaps, pairs / 10);
  RecordProperty("contacts", contacts);
  RecordProperty("contacts_between_grid_points", grid_missed_but_real);
}

}  // namespace
