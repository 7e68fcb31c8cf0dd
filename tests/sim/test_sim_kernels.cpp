// Unit tests of the engine's kernels: contact times, the collision rule, e(u), the calendar,
// and periodic images across every edge and corner.

#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <vector>

#include "gran/sim/cache_aligned.hpp"
#include "gran/sim/collision_rule.hpp"
#include "gran/sim/engine.hpp"
#include "gran/sim/error.hpp"
#include "gran/sim/event_calendar.hpp"
#include "gran/sim/motion.hpp"
#include "gran/sim/random.hpp"
#include "gran/sim/restitution.hpp"

namespace gran::sim {
namespace {

TEST(ContactTime, HeadOn) {
  // Centres 3 sigma apart closing at 2 v0: the gap of 2 sigma closes at t = 1.
  EXPECT_DOUBLE_EQ(ballistic_contact_time(3.0, 0.0, -2.0, 0.0, 1.0), 1.0);
  // Receding pair: never.
  EXPECT_TRUE(std::isinf(ballistic_contact_time(3.0, 0.0, 2.0, 0.0, 1.0)));
}

TEST(ContactTime, Grazing) {
  // Impact parameter h < sigma: contact when the x-separation is sqrt(1 - h^2).
  const double h = 0.999;
  EXPECT_NEAR(ballistic_contact_time(5.0, h, -1.0, 0.0, 1.0), 5.0 - std::sqrt(1.0 - h * h), 1e-13);
  // Impact parameter just above sigma: a miss.
  EXPECT_TRUE(std::isinf(ballistic_contact_time(5.0, 1.0 + 1e-9, -1.0, 0.0, 1.0)));
}

TEST(ContactTime, StableRootForTinyGap) {
  // Gap g = 2^-30 sigma closed head-on at 1000 v0: t = g / 1000. Forming c = r^2 - sigma^2
  // rounds away g^2 (relative error g / 2 = 4.7e-10 of the input), hence tolerance 1e-8.
  const double g = std::ldexp(1.0, -30);
  const double t = ballistic_contact_time(1.0 + g, 0.0, -1000.0, 0.0, 1.0);
  EXPECT_NEAR(t / (g / 1000.0), 1.0, 1e-8);
}

TEST(ContactTime, RootResidualIsAtRoundingLevelForNearContacts) {
  // Pairs 1e-12 .. 1e-1 sigma from contact, approaching from random directions: the stable
  // root is never negative and puts the pair at |r(t)| = sigma to rounding (|r(t)|^2 - 1
  // within 1e-13; a cancelling root form can miss by up to ~1e-16 |b| / v^2 in t).
  Rng rng(3, RngStream::initial_state);
  int hits = 0;
  for (int k = 0; k < 100000; ++k) {
    const double gap = std::pow(10.0, -1.0 - 11.0 * rng.uniform());
    const double phi = rng.angle();
    const double dx = (1.0 + gap) * std::cos(phi), dy = (1.0 + gap) * std::sin(phi);
    const double speed = std::pow(10.0, 3.0 * rng.uniform() - 1.0);
    const double psi = rng.angle();
    const double dvx = speed * std::cos(psi), dvy = speed * std::sin(psi);
    const double t = ballistic_contact_time(dx, dy, dvx, dvy, 1.0);
    if (std::isinf(t)) continue;
    ++hits;
    ASSERT_GE(t, 0.0);
    const double rx = dx + dvx * t, ry = dy + dvy * t;
    ASSERT_NEAR(rx * rx + ry * ry, 1.0, 1e-13) << "gap " << gap << " speed " << speed;
  }
  EXPECT_GT(hits, 10000);
}

TEST(ContactTime, TouchingAndApproachingCollidesNow) {
  EXPECT_EQ(ballistic_contact_time(1.0 - 1e-15, 0.0, -1.0, 0.0, 1.0), 0.0);
}

TEST(ContactTime, HorizonPruneNeverDropsAnEarlierRoot) {
  Rng rng(11, RngStream::initial_state);
  for (int k = 0; k < 100000; ++k) {
    const double dx = 1.0 + 3.0 * rng.uniform(), dy = 3.0 * (rng.uniform() - 0.5);
    const double dvx = rng.normal(), dvy = rng.normal();
    const double t = ballistic_contact_time(dx, dy, dvx, dvy, 1.0);
    const double horizon = 3.0 * rng.uniform();
    const double pruned = ballistic_contact_time(dx, dy, dvx, dvy, 1.0, horizon);
    if (t < horizon * (1.0 - 1e-12)) {
      EXPECT_EQ(pruned, t);
    }
  }
}

TEST(CellExit, BallisticWalls) {
  const AxisExit up = ballistic_cell_exit(0.25, 0.5, 0.0, 1.0);
  EXPECT_DOUBLE_EQ(up.time, 1.5);
  EXPECT_EQ(up.direction, +1);
  const AxisExit down = ballistic_cell_exit(0.25, -0.5, 0.0, 1.0);
  EXPECT_DOUBLE_EQ(down.time, 0.5);
  EXPECT_EQ(down.direction, -1);
  EXPECT_TRUE(std::isinf(ballistic_cell_exit(0.25, 0.0, 0.0, 1.0).time));
  // A rounding error past the wall it moves towards: leaves now, never a negative time.
  EXPECT_EQ(ballistic_cell_exit(1.0 + 1e-16, 0.5, 0.0, 1.0).time, 0.0);
}

/// A straight flight in the cell [3, 4.01] x [7, 8.01]: case k of a run of random cases, one
/// in ten with a resting x axis, with a resting y axis, starting a rounding error outside the
/// cell in x, in y, with an exact tie between the axes, or at rest.
struct ExitCase {
  double x, y, vx, vy;
  static constexpr double lower_x = 3.0, upper_x = 4.01, lower_y = 7.0, upper_y = 8.01;
};
ExitCase exit_case(Rng& rng, int k) {
  const double speeds[] = {0.0, 0.5, -0.5};
  using C = ExitCase;
  ExitCase c{C::lower_x + (C::upper_x - C::lower_x) * rng.uniform(),
             C::lower_y + (C::upper_y - C::lower_y) * rng.uniform(), rng.normal(), rng.normal()};
  if (k % 10 == 0) c.vx = speeds[k % 3];
  if (k % 10 == 1) c.vy = speeds[k % 3];
  if (k % 10 == 2) c.x = std::nextafter(C::upper_x, 10.0);
  if (k % 10 == 3) c.y = std::nextafter(C::lower_y, 0.0);
  if (k % 10 == 4) c.x = C::lower_x + (c.y - C::lower_y), c.vx = c.vy;  // a tie between the axes
  if (k % 10 == 5) c.vx = c.vy = 0.0;
  return c;
}

TEST(CellExit, FirstExitOfBothAxesAgreesWithOneAxisAtATime) {
  // The two-lane exit used by the engine against two calls of the one-axis form: the same
  // time (to the sign of a zero), axis and direction.
  Rng rng(17, RngStream::initial_state);
  for (int k = 0; k < 20000; ++k) {
    const ExitCase c = exit_case(rng, k);
    const AxisExit ex = ballistic_cell_exit(c.x, c.vx, c.lower_x, c.upper_x);
    const AxisExit ey = ballistic_cell_exit(c.y, c.vy, c.lower_y, c.upper_y);
    const CellCrossing first =
        ballistic_first_exit(c.x, c.y, c.vx, c.vy, c.lower_x, c.upper_x, c.lower_y, c.upper_y);
    const AxisExit& expected = ex.time <= ey.time ? ex : ey;
    ASSERT_EQ(first.time, expected.time) << "case " << k;
    ASSERT_EQ(first.axis, ex.time <= ey.time ? 0 : 1) << "case " << k;
    ASSERT_EQ(first.direction, expected.direction) << "case " << k;
  }
  EXPECT_TRUE(std::isinf(ballistic_first_exit(3.5, 7.5, 0.0, 0.0, 3.0, 4.0, 7.0, 8.0).time));
}

TEST(CellExit, PortableFirstExitIsTheSse2OneBitForBit) {
  // The engine takes the SSE2 form where the compiler offers SSE2 and the portable one
  // elsewhere: both must give the same time (compared with ==, so +0 and -0 are one time:
  // both start a flight now), axis and direction.
#ifndef __SSE2__
  GTEST_SKIP() << "no SSE2 form in this build";
#else
  Rng rng(18, RngStream::initial_state);
  for (int k = 0; k < 20000; ++k) {
    const ExitCase c = exit_case(rng, k);
    const CellCrossing simd =
        ballistic_first_exit_sse2(c.x, c.y, c.vx, c.vy, c.lower_x, c.upper_x, c.lower_y, c.upper_y);
    const CellCrossing portable = ballistic_first_exit_scalar(c.x, c.y, c.vx, c.vy, c.lower_x,
                                                              c.upper_x, c.lower_y, c.upper_y);
    ASSERT_EQ(simd.time, portable.time) << "case " << k;
    ASSERT_EQ(simd.axis, portable.axis) << "case " << k;
    ASSERT_EQ(simd.direction, portable.direction) << "case " << k;
  }
#endif
}

/// A policy that lacks cell_exit: the concept must reject it (Ballistic and Accelerated are
/// asserted to satisfy it where they are defined).
struct WithoutCellExit : Ballistic {
  static void cell_exit() = delete;
};
static_assert(MotionPolicy<Ballistic>);
static_assert(!MotionPolicy<WithoutCellExit>);
static_assert(!MotionPolicy<int>);

TEST(CellPlace, CellAndExitAreSetIndependently) {
  // The engine writes the exit with every prediction and the cell with every crossing; each
  // must leave the other untouched, over the whole range of columns and rows.
  static_assert(sizeof(CellPlace) == 4);
  const int m = CellPlace::max_cells_per_side;
  const int columns[] = {0, 1, 2, 12345, m - 1, m};
  for (const int column : columns) {
    for (const int row : columns) {
      for (int axis = 0; axis < 2; ++axis) {
        for (const int direction : {-1, 1}) {
          CellPlace place;
          place.set_exit(axis, direction);
          place.set_cell(column, row);
          ASSERT_EQ(place.column(), column);
          ASSERT_EQ(place.row(), row);
          ASSERT_EQ(place.exit_axis(), axis);
          ASSERT_EQ(place.exit_direction(), direction);
          place.set_exit(1 - axis, -direction);
          ASSERT_EQ(place.column(), column);
          ASSERT_EQ(place.row(), row);
          ASSERT_EQ(place.exit_axis(), 1 - axis);
          ASSERT_EQ(place.exit_direction(), -direction);
        }
      }
    }
  }
}

TEST(CacheAlignedVector, StartsOnACacheLineAtEverySize) {
  // The calendar's groups of 8 children must each be one 64-byte line: its storage must start
  // on a line boundary, small or large (std::allocator gives 16 bytes; for blocks of about a
  // megabyte and more glibc returns page + 16), and growth keeps the values.
  for (const std::size_t n :
       {std::size_t{1}, std::size_t{9}, std::size_t{1000}, std::size_t{1} << 18}) {
    CacheAlignedVector<double> v(n, 1.5);
    EXPECT_EQ(reinterpret_cast<std::uintptr_t>(v.data()) % 64, 0U) << n;
    v.resize(3 * n + 5, 2.5);
    EXPECT_EQ(reinterpret_cast<std::uintptr_t>(v.data()) % 64, 0U) << n;
    EXPECT_EQ(v[n - 1], 1.5);
    EXPECT_EQ(v.back(), 2.5);
  }
}

TEST(CollisionRule, ConservesMomentumAndLosesTheStatedEnergy) {
  Rng rng(5, RngStream::initial_state);
  const Restitution paper(RestitutionModel::paper, 0.7, 0.75, 1.0);
  for (int k = 0; k < 10000; ++k) {
    const double angle = rng.angle();
    const double kx = std::cos(angle), ky = std::sin(angle);
    double v1x = rng.normal(), v1y = rng.normal(), v2x = rng.normal(), v2y = rng.normal();
    if ((v1x - v2x) * kx + (v1y - v2y) * ky <= 0.0) std::swap(v1x, v2x), std::swap(v1y, v2y);
    if ((v1x - v2x) * kx + (v1y - v2y) * ky <= 0.0) continue;
    const double px = v1x + v2x, py = v1y + v2y;
    const double e0 = 0.5 * (v1x * v1x + v1y * v1y + v2x * v2x + v2y * v2y);
    const CollisionOutcome out = apply_collision(v1x, v1y, v2x, v2y, kx, ky, paper);
    // Rounding of the two opposite updates only.
    EXPECT_NEAR(v1x + v2x, px, 1e-14);
    EXPECT_NEAR(v1y + v2y, py, 1e-14);
    const double e1 = 0.5 * (v1x * v1x + v1y * v1y + v2x * v2x + v2y * v2y);
    const double u = out.approach_speed;
    EXPECT_NEAR(e0 - e1, (1.0 - out.restitution * out.restitution) * u * u / 4.0, 1e-13 * e0);
    EXPECT_NEAR(out.impulse, (1.0 + out.restitution) * u / 2.0, 1e-15 * (1.0 + u));
    // The normal relative velocity is reversed and scaled by e.
    EXPECT_NEAR((v1x - v2x) * kx + (v1y - v2y) * ky, -out.restitution * u, 1e-13 * (1.0 + u));
  }
}

TEST(Restitution, PaperModelAtAndAroundV0) {
  const Restitution e(RestitutionModel::paper, 0.7, 0.75, 1.0);
  EXPECT_DOUBLE_EQ(e(1.0), 0.7);
  EXPECT_DOUBLE_EQ(e(3.0), 0.7);
  EXPECT_NEAR(e(1.0 - 1e-9), 0.7, 1e-9);  // continuous at v0
  EXPECT_NEAR(e(0.5), 1.0 - 0.3 * std::pow(0.5, 0.75), 1e-15);
  EXPECT_NEAR(e(1e-8), 1.0, 1e-5);  // e -> 1 as u -> 0
  EXPECT_DOUBLE_EQ(e(0.0), 1.0);
  // Another v0 and beta: B = (1 - epsilon) v0^-beta, general-exponent path.
  const Restitution f(RestitutionModel::paper, 0.5, 0.5, 2.0);
  EXPECT_NEAR(f(1.0), 1.0 - 0.5 * std::pow(2.0, -0.5), 1e-15);
  EXPECT_DOUBLE_EQ(f(2.0), 0.5);
  EXPECT_DOUBLE_EQ(Restitution(RestitutionModel::constant, 0.9, 0.75, 1.0)(0.1), 0.9);
  EXPECT_DOUBLE_EQ(Restitution(RestitutionModel::elastic, 0.3, 0.75, 1.0)(5.0), 1.0);
}

TEST(Restitution, RefusesBadParametersNamingTheOption) {
  try {
    Restitution(RestitutionModel::paper, 1.5, 0.75, 1.0);
    FAIL() << "epsilon > 1 accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("--epsilon"), std::string::npos);
  }
  EXPECT_THROW(Restitution(RestitutionModel::paper, 0.7, -1.0, 1.0), std::invalid_argument);
  EXPECT_THROW(Restitution(RestitutionModel::paper, 0.7, 0.75, 0.0), std::invalid_argument);
}

TEST(EventCalendar, TopIsTheEarliestAfterRandomUpdates) {
  for (const std::size_t n : {1UL, 2UL, 7UL, 64UL, 1000UL}) {
    EventCalendar calendar(n);
    std::vector<double> times(n, INFINITY);
    Rng rng(n, RngStream::initial_state);
    for (int k = 0; k < 40000; ++k) {
      // Half the updates reschedule the earliest particle, as the event loop does; in the
      // second half times come from 10 values, so ties are common.
      const std::size_t i =
          rng.uniform() < 0.5 ? static_cast<std::size_t>(calendar.top().index) : rng.below(n);
      const double u = rng.uniform();
      times[i] = rng.uniform() < 0.05 ? INFINITY : (k < 20000 ? u : std::floor(10.0 * u) / 10.0);
      calendar.update(i, times[i]);
      const auto best = std::min_element(times.begin(), times.end());  // the first, on ties
      ASSERT_EQ(calendar.top().time, *best);
      if (std::isfinite(*best)) {
        ASSERT_EQ(static_cast<std::size_t>(calendar.top().index), best - times.begin())
            << "ties go to the lowest index";
      }
    }
  }
}

TEST(EventCalendar, PortableGroupKernelsAreTheSse2OnesBitForBit) {
  // The descent's two kernels over one group of 8 times, SSE2 against the portable form:
  // the same minimum above the threshold (bit for bit: no arithmetic, only selection) and the
  // same mask of equal children, with ties, +infinity (an idle particle) and thresholds below,
  // at and above every child.
#ifndef __SSE2__
  GTEST_SKIP() << "no SSE2 form in this build";
#else
  Rng rng(19, RngStream::initial_state);
  CacheAlignedVector<double> group(8);
  for (int trial = 0; trial < 20000; ++trial) {
    for (double& t : group) {
      const double u = rng.uniform();
      t = u < 0.1 ? INFINITY : (trial % 2 == 0 ? u : std::floor(4.0 * u) / 4.0);
    }
    const double pick = group[rng.below(8)];
    const double thresholds[] = {-1.0, pick, std::nextafter(pick, 0.0), rng.uniform(), INFINITY};
    for (const double threshold : thresholds) {
      const double simd = EventCalendar::minimum_above_sse2(group.data(), threshold);
      const double portable = EventCalendar::minimum_above_scalar(group.data(), threshold);
      ASSERT_EQ(std::bit_cast<std::uint64_t>(simd), std::bit_cast<std::uint64_t>(portable))
          << "trial " << trial << ", threshold " << threshold;
      ASSERT_EQ(EventCalendar::holding_sse2(group.data(), threshold),
                EventCalendar::holding_scalar(group.data(), threshold))
          << "trial " << trial << ", value " << threshold;
    }
    ASSERT_EQ(EventCalendar::holding_sse2(group.data(), pick),
              EventCalendar::holding_scalar(group.data(), pick));
    ASSERT_NE(EventCalendar::holding_scalar(group.data(), pick), 0U);
  }
#endif
}

TEST(EventCalendar, RunnerUpSearchFindsTheNextEventOrGivesUp) {
  // The look-ahead's search (EventLookAhead): from top(runner, gap), stepping down must
  // reach the particle with the earliest time later than the top's by more than `gap`, and
  // must give up, not land elsewhere, when that particle is rescheduled mid-search.
  constexpr double gap = 1e-9;
  for (const std::size_t n : {2UL, 9UL, 64UL, 1000UL, 40000UL}) {
    EventCalendar calendar(n);
    std::vector<double> times(n);
    Rng rng(n, RngStream::initial_state);
    for (std::size_t i = 0; i < n; ++i) {
      times[i] = rng.uniform();
      calendar.update(i, times[i]);
    }
    for (int trial = 0; trial < 200; ++trial) {
      const auto first = static_cast<std::size_t>(calendar.top().index);
      // Half the trials give the earliest particle a partner entry a rounding error later, in
      // its own group of 8 (the engine numbers particles in cell order, so partners are
      // close; a partner in another subtree would hide that subtree from the search).
      const std::size_t partner = first ^ 1U;
      const bool with_partner = partner < n && trial % 2 == 1;
      if (with_partner) calendar.update(partner, times[first] + 1e-13);
      EventCalendar::RunnerUp runner;
      const EventCalendar::Entry top = calendar.top(runner, gap);
      ASSERT_EQ(top.index, calendar.top().index);
      std::size_t expected = n;
      for (std::size_t i = 0; i < n; ++i) {
        const double t = with_partner && i == partner ? times[first] + 1e-13 : times[i];
        if (t > top.time + gap && (expected == n || t < times[expected])) expected = i;
      }
      if (expected == n) {  // n = 2 with a partner: nobody else
        ASSERT_TRUE(std::isinf(runner.time));
      } else {
        EventCalendar::RunnerUp search = runner;
        calendar.start_search(search);
        for (int step = 0; step < 16 && search.level > 0; ++step) {
          ASSERT_TRUE(calendar.step_down(search));
        }
        ASSERT_EQ(search.node, expected) << "n = " << n << ", trial " << trial;
        ASSERT_EQ(search.time, times[expected]);
      }
      if (expected < n && runner.level > 0) {
        // Rescheduled before the search reaches it: every step either still finds the time
        // or gives up; none lands on another particle.
        calendar.update(expected, times[expected] + 0.5);
        EventCalendar::RunnerUp stale = runner;
        calendar.start_search(stale);
        for (int step = 0; step < 16 && stale.level > 0 && calendar.step_down(stale); ++step) {
        }
        EXPECT_TRUE(std::isinf(stale.time)) << "n = " << n << ", trial " << trial;
        calendar.update(expected, times[expected]);
      }
      if (with_partner) calendar.update(partner, times[partner]);
      times[first] += 1.0;  // the event loop's usual move: the earliest particle gets later
      calendar.update(first, times[first]);
    }
  }
}

// Two disks that meet across the periodic boundary (edge or corner), in a box big enough for
// a 10 x 10 cell grid (resting filler disks in the middle keep N large enough).
struct PairAcross {
  Eigen::Vector2d r0, r1, v0, v1;
};

void expect_collision_across(const PairAcross& pair) {
  const double box = 10.0;
  EngineSetup setup;
  setup.box = box;
  setup.position = {pair.r0, pair.r1};
  setup.velocity = {pair.v0, pair.v1};
  for (int k = 0; k < 30; ++k) {
    setup.position.emplace_back(2.5 + (k % 6) * 1.1, 3.5 + (k / 6) * 1.1);
    setup.velocity.emplace_back(0.0, 0.0);
  }
  NoForcing forcing;
  Engine<Ballistic> engine(setup, forcing);
  ASSERT_EQ(engine.size(), 32U);
  // Minimum-image gap and approach speed give the contact time by hand.
  Eigen::Vector2d d = pair.r1 - pair.r0;
  for (int a = 0; a < 2; ++a) d[a] -= box * std::round(d[a] / box);
  const Eigen::Vector2d k = d.normalized();
  const double u = (pair.v0 - pair.v1).dot(k);
  const double t_contact = (d.norm() - 1.0) / u;  // head-on along k
  engine.run_until(0.5 * t_contact);
  EXPECT_EQ(engine.tally().collisions, 0);
  engine.reset_tally();
  engine.run_until(t_contact);  // to 1.5 t_contact: the contact is in this interval
  EXPECT_EQ(engine.tally().collisions, 1);
  // Elastic head-on collision of equal masses: the velocities are exchanged.
  EXPECT_NEAR((engine.velocity_of(0) - pair.v1).norm(), 0.0, 1e-12);
  EXPECT_NEAR((engine.velocity_of(1) - pair.v0).norm(), 0.0, 1e-12);
  // Wrapped into [0, L) at the synchronisation.
  for (int a = 0; a < 2; ++a) {
    EXPECT_GE(engine.position(0)[a], 0.0);
    EXPECT_LT(engine.position(0)[a], box);
  }
}

TEST(PeriodicImages, CollisionAcrossEachEdge) {
  const double s = 1.0 / std::sqrt(1.0);
  // Left/right edge, both orders.
  expect_collision_across({{0.3, 5.0}, {9.2, 5.0}, {-s, 0.0}, {s, 0.0}});
  expect_collision_across({{9.2, 5.0}, {0.3, 5.0}, {s, 0.0}, {-s, 0.0}});
  // Bottom/top edge, both orders.
  expect_collision_across({{5.0, 0.3}, {5.0, 9.2}, {0.0, -s}, {0.0, s}});
  expect_collision_across({{5.0, 9.2}, {5.0, 0.3}, {0.0, s}, {0.0, -s}});
}

TEST(PeriodicImages, CollisionAcrossEachCorner) {
  const double s = 1.0 / std::sqrt(2.0);
  expect_collision_across({{0.2, 0.2}, {9.4, 9.4}, {-s, -s}, {s, s}});  // (0,0) <-> (L,L)
  expect_collision_across({{9.8, 0.2}, {0.6, 9.4}, {s, -s}, {-s, s}});  // (L,0) <-> (0,L)
  expect_collision_across({{9.4, 9.4}, {0.2, 0.2}, {s, s}, {-s, -s}});
  expect_collision_across({{0.6, 9.4}, {9.8, 0.2}, {-s, s}, {s, -s}});
}

TEST(OverlapChecker, DetectsAPlantedOverlap) {
  EngineSetup setup;
  setup.box = 10.0;
  setup.position = {{2.0, 2.0}, {2.9, 2.0}, {6.0, 6.0}};  // 0 and 1 overlap by 0.1 sigma
  setup.velocity = {{0.0, 0.0}, {0.0, 0.0}, {0.0, 0.0}};
  NoForcing forcing;
  try {
    Engine<Ballistic> engine(setup, forcing);
    FAIL() << "overlap not detected";
  } catch (const SimulationError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("overlap"), std::string::npos) << what;
    EXPECT_NE(what.find("particles 0 and 1"), std::string::npos) << what;
  }
  // Across the periodic edge too.
  setup.position = {{0.2, 5.0}, {9.5, 5.0}, {5.0, 5.0}};
  EXPECT_THROW(Engine<Ballistic>(setup, forcing), SimulationError);
  // Touching exactly is fine.
  setup.position = {{2.0, 2.0}, {3.0, 2.0}, {6.0, 6.0}};
  EXPECT_NO_THROW(Engine<Ballistic>(setup, forcing));
}

}  // namespace
}  // namespace gran::sim
