// The co-moving flow field (flow_field.hpp) and its derived fields (vortex_structure.hpp) on
// synthetic frames with known answers.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>
#include <stdexcept>
#include <string>

#include "gran/analysis/flow_field.hpp"
#include "gran/analysis/vortex_structure.hpp"

namespace gran::analysis {
namespace {

using formats::Frame;

Frame random_frame(std::size_t n, double box, std::mt19937_64& rng, double temperature = 1.0) {
  std::uniform_real_distribution<double> uniform(0.0, box);
  std::normal_distribution<double> gauss(0.0, std::sqrt(temperature));
  Frame frame;
  frame.box = {box, box};
  for (std::size_t i = 0; i < n; ++i) {
    frame.position.emplace_back(uniform(rng), uniform(rng));
    frame.velocity.emplace_back(gauss(rng), gauss(rng));
  }
  return frame;
}

std::size_t bin_at(const FlowGrid& grid, double x, double y) {
  const auto ix = static_cast<std::size_t>(std::lround(x / grid.bin) + grid.half_bins);
  const auto iy = static_cast<std::size_t>(std::lround(y / grid.bin) + grid.half_bins);
  return iy * static_cast<std::size_t>(grid.side()) + ix;
}

/// Every pair by brute force with the minimum image: the reference the cell list must match.
FlowFieldSums brute_force(const FlowGrid& grid, const Frame& origin, const Frame& later,
                          bool subtract_mean) {
  Eigen::Vector2d mean_o = Eigen::Vector2d::Zero();
  Eigen::Vector2d mean_l = Eigen::Vector2d::Zero();
  if (subtract_mean) {
    for (std::size_t i = 0; i < origin.size(); ++i) {
      mean_o += origin.velocity[i] / static_cast<double>(origin.size());
      mean_l += later.velocity[i] / static_cast<double>(later.size());
    }
  }
  FlowFieldSums sums;
  sums.sum_x.assign(grid.bins(), 0.0);
  sums.sum_y.assign(grid.bins(), 0.0);
  sums.count.assign(grid.bins(), 0.0);
  const Eigen::Vector2d box = origin.box;
  for (std::size_t i = 0; i < origin.size(); ++i) {
    const Eigen::Vector2d v = origin.velocity[i] - mean_o;
    const double theta = std::atan2(v.y(), v.x());
    // Clockwise by theta.
    Eigen::Matrix2d rotate;
    rotate << std::cos(theta), std::sin(theta), -std::sin(theta), std::cos(theta);
    sums.centres += 1.0;
    sums.origin_x += (rotate * (later.velocity[i] - mean_l)).x();
    for (std::size_t j = 0; j < origin.size(); ++j) {
      if (j == i) continue;
      Eigen::Vector2d d = later.position[j] - origin.position[i];
      d.x() -= box.x() * std::round(d.x() / box.x());
      d.y() -= box.y() * std::round(d.y() / box.y());
      const Eigen::Vector2d r = rotate * d;
      const double fx = r.x() / grid.bin + grid.half_bins + 0.5;
      const double fy = r.y() / grid.bin + grid.half_bins + 0.5;
      if (fx < 0 || fy < 0 || fx >= grid.side() || fy >= grid.side()) continue;
      const std::size_t b =
          static_cast<std::size_t>(static_cast<int>(fy) * grid.side() + static_cast<int>(fx));
      const Eigen::Vector2d w = rotate * (later.velocity[j] - mean_l);
      sums.sum_x[b] += w.x();
      sums.sum_y[b] += w.y();
      sums.count[b] += 1.0;
    }
  }
  return sums;
}

/// Every pair with the kernel's own arithmetic (the same wrapping, mean velocity, rotation and
/// bin expressions, minimum image): each pair gives the kernel's terms to the bit, so the sums
/// may differ by summation order only. `magnitude` holds per bin the sums of |terms|, which
/// bound that rounding.
struct Reference {
  FlowFieldSums sums;
  std::vector<double> magnitude_x, magnitude_y;
};

Reference same_arithmetic(const FlowGrid& grid, const Frame& origin, const Frame& later,
                          bool subtract_mean) {
  const auto mean_of = [subtract_mean](const Frame& f) {
    Eigen::Vector2d sum = Eigen::Vector2d::Zero();
    for (const auto& v : f.velocity) sum += v;
    return subtract_mean ? Eigen::Vector2d(sum / static_cast<double>(f.size()))
                         : Eigen::Vector2d::Zero();
  };
  const auto wrap = [](const Eigen::Vector2d& p, const Eigen::Vector2d& box) {
    Eigen::Vector2d w{p.x() - box.x() * std::floor(p.x() / box.x()),
                      p.y() - box.y() * std::floor(p.y() / box.y())};
    if (w.x() >= box.x()) w.x() = 0.0;
    if (w.y() >= box.y()) w.y() = 0.0;
    return w;
  };
  // The image k L (k = -1, 0, 1) of a wrapped coordinate nearest to the centre's.
  const auto image = [](double to, double from, double length) {
    const double d = to - from;
    return d > 0.5 * length ? -length : (d < -0.5 * length ? length : 0.0);
  };
  const Eigen::Vector2d mean_o = mean_of(origin);
  const Eigen::Vector2d mean_l = mean_of(later);
  double square_sum = 0.0;
  for (const auto& v : origin.velocity) square_sum += v.squaredNorm();
  const double min_speed = 1e-9 * std::sqrt(square_sum / static_cast<double>(origin.size()));
  const Eigen::Vector2d box = later.box;
  Reference ref;
  FlowFieldSums& sums = ref.sums;
  for (auto* v : {&sums.sum_x, &sums.sum_y, &sums.count, &ref.magnitude_x, &ref.magnitude_y}) {
    v->assign(grid.bins(), 0.0);
  }
  const double side = grid.side();
  for (std::size_t i = 0; i < origin.size(); ++i) {
    const Eigen::Vector2d home = wrap(origin.position[i], origin.box);
    const Eigen::Vector2d v = origin.velocity[i] - mean_o;
    const double speed = std::hypot(v.x(), v.y());
    if (!(speed > min_speed)) {
      sums.skipped += 1.0;
      continue;
    }
    const double c = v.x() / speed;
    const double s = v.y() / speed;
    sums.centres += 1.0;
    const Eigen::Vector2d own = later.velocity[i] - mean_l;
    sums.origin_x += c * own.x() + s * own.y();
    sums.origin_y += c * own.y() - s * own.x();
    for (std::size_t j = 0; j < later.size(); ++j) {
      if (j == i) continue;
      const Eigen::Vector2d p = wrap(later.position[j], box);
      const double dx = p.x() + (image(p.x(), home.x(), box.x()) - home.x());
      const double dy = p.y() + (image(p.y(), home.y(), box.y()) - home.y());
      const double fx = (c * dx + s * dy) * (1.0 / grid.bin) + (grid.half_bins + 0.5);
      const double fy = (c * dy - s * dx) * (1.0 / grid.bin) + (grid.half_bins + 0.5);
      if (!(fx >= 0.0 && fx < side && fy >= 0.0 && fy < side)) continue;
      const auto b =
          static_cast<std::size_t>(static_cast<int>(fy) * grid.side() + static_cast<int>(fx));
      const Eigen::Vector2d w = later.velocity[j] - mean_l;
      const double along = c * w.x() + s * w.y();
      const double across = c * w.y() - s * w.x();
      sums.sum_x[b] += along;
      sums.sum_y[b] += across;
      sums.count[b] += 1.0;
      ref.magnitude_x[b] += std::abs(along);
      ref.magnitude_y[b] += std::abs(across);
    }
  }
  return ref;
}

/// The kernel's sums against the reference: counts exactly; sums to 1e-12 of the sum of |terms|
/// (reordering n terms moves a sum by at most about n eps times that, 1e-13 for the few
/// thousand terms of a bin here), so any pair lost, doubled or put in another bin fails.
void expect_same_sums(const FlowFieldSums& fast, const Reference& ref) {
  const FlowFieldSums& slow = ref.sums;
  EXPECT_EQ(fast.centres, slow.centres);
  EXPECT_EQ(fast.skipped, slow.skipped);
  EXPECT_NEAR(fast.origin_x, slow.origin_x, 1e-12 * std::max(1.0, std::abs(slow.origin_x)));
  EXPECT_NEAR(fast.origin_y, slow.origin_y, 1e-12 * std::max(1.0, std::abs(slow.origin_y)));
  for (std::size_t k = 0; k < slow.count.size(); ++k) {
    ASSERT_EQ(fast.count[k], slow.count[k]) << "bin " << k;
    ASSERT_LE(std::abs(fast.sum_x[k] - slow.sum_x[k]), 1e-12 * ref.magnitude_x[k]) << "bin " << k;
    ASSERT_LE(std::abs(fast.sum_y[k] - slow.sum_y[k]), 1e-12 * ref.magnitude_y[k]) << "bin " << k;
  }
}

TEST(FlowGrid, BinsAreCentredOnTheOrigin) {
  FlowField field({.extent = 3.0, .bin = 0.5});
  const FlowGrid& grid = field.grid();
  EXPECT_EQ(grid.half_bins, 6);
  EXPECT_EQ(grid.side(), 13);
  EXPECT_DOUBLE_EQ(grid.centre(0), -3.0);
  EXPECT_DOUBLE_EQ(grid.centre(6), 0.0);
  EXPECT_DOUBLE_EQ(grid.half_width(), 3.25);
  EXPECT_EQ(grid.origin_index(), 6u * 13u + 6u);
}

TEST(FlowField, RejectsBadOptionsNamingTheOption) {
  const auto message_of = [](FlowFieldConfig options) {
    try {
      FlowField field(options);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("no exception");
  };
  EXPECT_NE(message_of({.extent = 0.0, .bin = 1.0}).find("--extent"), std::string::npos);
  EXPECT_NE(message_of({.extent = 5.0, .bin = -1.0}).find("--bin"), std::string::npos);
  EXPECT_NE(message_of({.extent = 5.0, .bin = 6.0}).find("--bin"), std::string::npos);
  EXPECT_NE(message_of({.extent = NAN, .bin = 1.0}).find("--extent"), std::string::npos);
}

TEST(FlowField, RejectsAGridLargerThanHalfTheBox) {
  std::mt19937_64 rng(1);
  const Frame frame = random_frame(50, 20.0, rng);
  FlowField field({.extent = 7.0, .bin = 1.0});  // half-diagonal 7.5 sqrt 2 = 10.6 > 10
  try {
    field.accumulate(frame);
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("--extent"), std::string::npos) << e.what();
  }
}

TEST(FlowField, RejectsAFrameWithoutVelocities) {
  std::mt19937_64 rng(2);
  Frame frame = random_frame(50, 30.0, rng);
  frame.velocity.clear();
  FlowField field({.extent = 5.0, .bin = 1.0});
  EXPECT_THROW(field.accumulate(frame), std::invalid_argument);
}

// A particle moving along +y and one moving along +x: after the clockwise rotation that takes
// each velocity to +x, the neighbour to the left of the motion lies at +y.
TEST(FlowField, RotationConventionForTwoParticles) {
  Frame frame;
  frame.box = {30.0, 30.0};
  frame.position = {{10.0, 10.0}, {8.5, 10.0}};
  frame.velocity = {{0.0, 1.0}, {0.5, 0.0}};
  FlowField field({.extent = 3.0, .bin = 0.5, .subtract_mean_velocity = false});
  field.accumulate(frame);
  const FlowFieldSums sums = field.total();
  const FlowGrid& grid = field.grid();
  // Seen from particle 0 (moving +y): particle 1 is on its left, at +y, moving "right" of it.
  const std::size_t left = bin_at(grid, 0.0, 1.5);
  EXPECT_DOUBLE_EQ(sums.count[left], 1.0);
  EXPECT_NEAR(sums.sum_x[left], 0.0, 1e-15);
  EXPECT_NEAR(sums.sum_y[left], -0.5, 1e-15);
  // Seen from particle 1 (moving +x, no rotation): particle 0 ahead at +x, moving +y.
  const std::size_t ahead = bin_at(grid, 1.5, 0.0);
  EXPECT_DOUBLE_EQ(sums.count[ahead], 1.0);
  EXPECT_NEAR(sums.sum_x[ahead], 0.0, 1e-15);
  EXPECT_NEAR(sums.sum_y[ahead], 1.0, 1e-15);
  double total = 0.0;
  for (double c : sums.count) total += c;
  EXPECT_EQ(total, 2.0);
  EXPECT_NEAR(sums.origin_x, 1.5, 1e-15);  // |v_0| + |v_1|
}

// Rotating the whole configuration by 90 degrees (positions about the box centre, velocities
// alike) must not change the co-moving field at all.
TEST(FlowField, RotatedConfigurationGivesTheSameField) {
  std::mt19937_64 rng(3);
  const double box = 40.0;
  const Frame a = random_frame(800, box, rng);
  Frame b = a;
  for (std::size_t i = 0; i < a.size(); ++i) {
    b.position[i] = {box - a.position[i].y(), a.position[i].x()};
    if (b.position[i].x() >= box) b.position[i].x() -= box;
    b.velocity[i] = {-a.velocity[i].y(), a.velocity[i].x()};
  }
  FlowField field_a({.extent = 8.0, .bin = 1.0});
  FlowField field_b({.extent = 8.0, .bin = 1.0});
  field_a.accumulate(a);
  field_b.accumulate(b);
  const FlowFieldSums sa = field_a.total();
  const FlowFieldSums sb = field_b.total();
  for (std::size_t k = 0; k < sa.count.size(); ++k) {
    ASSERT_EQ(sa.count[k], sb.count[k]) << "bin " << k;
    ASSERT_NEAR(sa.sum_x[k], sb.sum_x[k], 1e-10) << "bin " << k;
    ASSERT_NEAR(sa.sum_y[k], sb.sum_y[k], 1e-10) << "bin " << k;
  }
}

TEST(FlowField, CellListMatchesBruteForce) {
  std::mt19937_64 rng(4);
  const Frame frame = random_frame(600, 36.0, rng);
  FlowField field({.extent = 9.0, .bin = 0.75});
  field.accumulate(frame);
  const FlowFieldSums fast = field.total();
  const FlowFieldSums slow = brute_force(field.grid(), frame, frame, true);
  EXPECT_NEAR(fast.origin_x, slow.origin_x, 1e-9);
  double binned = 0.0;
  for (std::size_t k = 0; k < fast.count.size(); ++k) {
    ASSERT_EQ(fast.count[k], slow.count[k]) << "bin " << k;
    ASSERT_NEAR(fast.sum_x[k], slow.sum_x[k], 1e-10) << "bin " << k;
    ASSERT_NEAR(fast.sum_y[k], slow.sum_y[k], 1e-10) << "bin " << k;
    binned += fast.count[k];
  }
  EXPECT_GT(binned, 5e4);  // the comparison covered many pairs
}

// The pair loop against every pair with the same arithmetic, on frames that exercise its
// geometry: a grid whose half-diagonal nearly reaches half the box (runs of cells wrap round
// the box and span most of a row), an oblong box, velocities exactly along the axes (the
// rotated grid's corners degenerate), a sparse frame (few particles in many cells), a lagged
// frame (separate cell lists, the particle itself found by its slot), the lab frame.
TEST(FlowField, PairLoopMatchesEveryPairWithTheSameArithmetic) {
  std::mt19937_64 rng(11);
  struct Case {
    const char* name;
    std::size_t n;
    Eigen::Vector2d box;
    double extent, bin;
    bool lagged, subtract_mean;
  };
  const Case cases[] = {
      {"dense, bin 0.75", 900, {36.0, 36.0}, 9.0, 0.75, false, true},
      {"grid near half the box", 700, {30.0, 30.0}, 9.5, 1.0, false, true},
      {"oblong box, lab frame", 800, {60.0, 27.0}, 8.0, 0.5, false, false},
      {"sparse", 40, {200.0, 150.0}, 30.0, 3.0, false, true},
      {"lagged", 700, {34.0, 40.0}, 7.0, 1.0, true, true},
  };
  for (const Case& test : cases) {
    SCOPED_TRACE(test.name);
    Frame origin = random_frame(test.n, 1.0, rng);
    origin.box = test.box;
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    for (auto& p : origin.position) p = {unit(rng) * test.box.x(), unit(rng) * test.box.y()};
    // Some velocities exactly along +-x and +-y (after the mean subtraction too: zero mean).
    for (std::size_t i = 0; i + 4 <= 12 && i + 4 <= origin.size(); i += 4) {
      origin.velocity[i] = {1.5, 0.0};
      origin.velocity[i + 1] = {-1.5, 0.0};
      origin.velocity[i + 2] = {0.0, 0.7};
      origin.velocity[i + 3] = {0.0, -0.7};
    }
    Frame later = origin;
    if (test.lagged) {
      for (std::size_t i = 0; i < later.size(); ++i) {
        later.position[i] += 1.3 * origin.velocity[i];  // unwrapped: the kernel wraps
        later.velocity[i] = {origin.velocity[i].y(), -origin.velocity[i].x()};
      }
    }
    FlowField field(
        {.extent = test.extent, .bin = test.bin, .subtract_mean_velocity = test.subtract_mean});
    if (test.lagged) {
      field.accumulate(origin, later);
    } else {
      field.accumulate(origin);
    }
    const Reference ref = same_arithmetic(field.grid(), origin, later, test.subtract_mean);
    expect_same_sums(field.total(), ref);
    // The comparison covered the pairs the density puts on the grid (half of them at least).
    double binned = 0.0;
    for (double n : ref.sums.count) binned += n;
    const double width = 2.0 * field.grid().half_width();
    const auto n = static_cast<double>(test.n);
    EXPECT_GT(binned, 0.5 * n * (n - 1) / (test.box.x() * test.box.y()) * width * width);
  }
}

// The work is split into pieces that do not depend on the thread count and added in piece
// order, so 1, 2 and 3 threads give the same bits, at equal times and lagged.
// A lagged field of a gas that drifts by D between the frames (every later position + D, every
// later velocity + V), given D, equals that of the gas at rest: the separations are taken in the
// centre of mass's frame. Positions on a grid of 2^-10 sigma and a D of that grid keep the
// shifted separations exact, so every pair lands in the same bin; the sums differ only by the
// rounding of the mean velocity. Without D the field is shifted, and the counts differ.
TEST(FlowField, LaggedFieldFollowsTheCentreOfMass) {
  std::mt19937_64 rng(12);
  Frame origin = random_frame(3000, 70.0, rng);
  for (auto& p : origin.position) p = (p * 1024.0).array().round() / 1024.0;
  Frame later = origin;
  for (std::size_t i = 0; i < later.size(); ++i) {
    later.position[i] += (origin.velocity[i] * 1024.0).array().round().matrix() / 1024.0;
  }
  const Eigen::Vector2d displacement(2.5, -1.25);
  const Eigen::Vector2d drift(0.6, -0.3);
  Frame drifted = later;
  for (std::size_t i = 0; i < drifted.size(); ++i) {
    drifted.position[i] += displacement;
    drifted.velocity[i] += drift;
  }
  const auto total = [&](const Frame& then, const Eigen::Vector2d& d) {
    FlowField field({.extent = 10.0, .bin = 1.0});
    field.accumulate(origin, then, d);
    return field.total();
  };
  const FlowFieldSums rest = total(later, Eigen::Vector2d::Zero());
  const FlowFieldSums followed = total(drifted, displacement);
  EXPECT_EQ(followed.count, rest.count);
  double scale = 0.0;
  for (std::size_t b = 0; b < rest.sum_x.size(); ++b) {
    scale = std::max({scale, std::abs(rest.sum_x[b]), std::abs(rest.sum_y[b])});
  }
  for (std::size_t b = 0; b < rest.sum_x.size(); ++b) {
    EXPECT_NEAR(followed.sum_x[b], rest.sum_x[b], 1e-12 * scale) << b;
    EXPECT_NEAR(followed.sum_y[b], rest.sum_y[b], 1e-12 * scale) << b;
  }
  EXPECT_NEAR(followed.origin_x, rest.origin_x, 1e-12 * std::abs(rest.origin_x));
  EXPECT_NE(total(drifted, Eigen::Vector2d::Zero()).count, rest.count);
  // The same arrays as origin and later frame with a displacement: a lagged pair, not the
  // equal-time shortcut.
  const Frame copy = origin;
  FlowField same({.extent = 10.0, .bin = 1.0}), copied({.extent = 10.0, .bin = 1.0});
  same.accumulate(origin, origin, displacement);
  copied.accumulate(origin, copy, displacement);
  EXPECT_EQ(same.total().count, copied.total().count);
  EXPECT_EQ(same.total().sum_x, copied.total().sum_x);
}

TEST(FlowField, AnyThreadCountGivesTheSameBits) {
  std::mt19937_64 rng(10);
  const Frame frame = random_frame(3000, 70.0, rng);
  Frame later = frame;
  for (std::size_t i = 0; i < later.size(); ++i) later.position[i] += 0.8 * frame.velocity[i];
  const auto sums_with = [&](std::size_t threads, bool lagged) {
    FlowField field({.extent = 10.0, .bin = 1.0, .threads = threads});
    if (lagged) {
      field.accumulate(frame, later);
    } else {
      field.accumulate(frame);
    }
    return field.total();
  };
  for (const bool lagged : {false, true}) {
    const FlowFieldSums one = sums_with(1, lagged);
    for (const std::size_t threads : {2u, 3u}) {
      SCOPED_TRACE(std::to_string(threads) + (lagged ? " threads, lagged" : " threads"));
      const FlowFieldSums many = sums_with(threads, lagged);
      EXPECT_EQ(many.centres, one.centres);
      EXPECT_EQ(many.origin_x, one.origin_x);
      EXPECT_EQ(many.origin_y, one.origin_y);
      EXPECT_EQ(many.count, one.count);
      EXPECT_EQ(many.sum_x, one.sum_x);  // vector ==: every bin to the bit
      EXPECT_EQ(many.sum_y, one.sum_y);
    }
  }
}

// Uniform flow, lab frame: every neighbour moves like the centre, so the conditional mean is
// exactly the flow speed along +x in every visited bin, and eq. 6 is that times the occupancy.
TEST(FlowField, UniformFlowGivesAUniformFieldEqualToTheFlow) {
  std::mt19937_64 rng(5);
  Frame frame = random_frame(1000, 40.0, rng);
  const Eigen::Vector2d flow{0.3, -0.7};
  for (auto& v : frame.velocity) v = flow;
  FlowField field({.extent = 6.0, .bin = 1.0, .subtract_mean_velocity = false});
  field.accumulate(frame);
  field.accumulate(frame);
  const FlowFieldResult r = field.result();
  EXPECT_NEAR(r.origin.mean, flow.norm(), 1e-12);
  std::size_t visited = 0;
  for (std::size_t k = 0; k < r.count.size(); ++k) {
    if (r.count[k] == 0.0) continue;
    ++visited;
    ASSERT_NEAR(r.mean_x[k], flow.norm(), 1e-12) << "bin " << k;
    ASSERT_NEAR(r.mean_y[k], 0.0, 1e-12) << "bin " << k;
    ASSERT_NEAR(r.u_x[k], flow.norm() * r.count[k] / r.centres, 1e-12) << "bin " << k;
  }
  EXPECT_GT(visited, r.count.size() - 5);

  // Relative to the frame mean the same flow is at rest: no particle defines a direction.
  FlowField relative({.extent = 6.0, .bin = 1.0});
  relative.accumulate(frame);
  EXPECT_EQ(relative.total().centres, 0.0);
  EXPECT_EQ(relative.total().skipped, 1000.0);
}

// Independent Gaussian velocities at random places: no correlation, so every off-origin bin's
// conditional mean is zero within its sampling error sqrt(T / count). Tolerance 5 standard
// errors per bin: with 289 bins the chance of one false alarm for independent samples is 2e-4
// (and the seed is fixed). The origin value is the mean speed sqrt(pi T / 2) of a 2D Maxwellian
// (5 standard errors of the 40000-sample mean, std of the speed 0.655 sqrt(T)).
TEST(FlowField, IndependentRandomVelocitiesGiveZeroExceptAtTheOrigin) {
  std::mt19937_64 rng(6);
  const double temperature = 1.0;
  FlowField field({.extent = 8.0, .bin = 1.0});
  const std::size_t frames = 20;
  for (std::size_t f = 0; f < frames; ++f) field.accumulate(random_frame(2000, 60.0, rng));
  const FlowFieldResult r = field.result(10);
  ASSERT_EQ(r.error_blocks, 10u);
  const double speed = std::sqrt(std::numbers::pi * temperature / 2.0);
  EXPECT_NEAR(r.origin.mean, speed, 5.0 * 0.655 / std::sqrt(40000.0));
  EXPECT_NEAR(r.origin_perpendicular.mean, 0.0, 5.0 * std::sqrt(temperature / 40000.0));

  std::vector<double> error_ratios;
  double mean_g = 0.0;
  for (std::size_t k = 0; k < r.count.size(); ++k) {
    if (k == r.grid.origin_index()) continue;
    const double standard_error = std::sqrt(temperature / r.count[k]);
    ASSERT_LT(std::abs(r.mean_x[k]), 5.0 * standard_error) << "bin " << k;
    ASSERT_LT(std::abs(r.mean_y[k]), 5.0 * standard_error) << "bin " << k;
    error_ratios.push_back(r.mean_x_error[k] / standard_error);
    mean_g += r.pair_distribution[k] / static_cast<double>(r.count.size() - 1);
  }
  // Block errors from 10 blocks scatter by about 1/sqrt(18) = 24 % each; their median over 288
  // bins must sit near the true sampling error.
  std::nth_element(error_ratios.begin(), error_ratios.begin() + 144, error_ratios.end());
  EXPECT_GT(error_ratios[144], 0.8);
  EXPECT_LT(error_ratios[144], 1.25);
  // Uniform random positions: g = 1 on average (3e6 neighbours binned: 0.1 % statistical).
  EXPECT_NEAR(mean_g, 1.0, 0.01);
  // The longest off-origin vector is noise: far below the origin value (paper's elastic 0.008
  // comes from a much larger sample; here the noise in u is about sqrt(T n B^2 / samples)).
  EXPECT_LT(r.ratio, 0.02);
}

// Frames made by moving every particle ballistically: with one common velocity (lab frame) the
// lagged pair density is the equal-time one shifted by |U| tau along +x, the field stays |U|
// along +x, and the particle's own velocity at t' is |U|.
TEST(FlowFieldLag, UniformMotionShiftsTheFieldDownstream) {
  std::mt19937_64 rng(7);
  Frame origin = random_frame(1500, 40.0, rng);
  const Eigen::Vector2d flow = Eigen::Vector2d(std::cos(0.4), std::sin(0.4)) * 0.8;
  for (auto& v : origin.velocity) v = flow;
  const double bin = 0.5;
  const double tau = 2.0 * bin / flow.norm();  // moves everything by two bins
  Frame later = origin;
  for (auto& p : later.position) {
    p += flow * tau;
    p.x() = std::fmod(p.x(), 40.0);
    p.y() = std::fmod(p.y(), 40.0);
  }
  FlowField equal({.extent = 5.0, .bin = bin, .subtract_mean_velocity = false});
  FlowField lagged({.extent = 5.0, .bin = bin, .subtract_mean_velocity = false});
  equal.accumulate(origin);
  lagged.accumulate(origin, later);
  const FlowFieldSums s0 = equal.total();
  const FlowFieldSums s1 = lagged.total();
  const int side = equal.grid().side();
  for (int iy = 0; iy < side; ++iy) {
    for (int ix = 2; ix < side; ++ix) {
      const auto k1 = static_cast<std::size_t>(iy * side + ix);
      const auto k0 = static_cast<std::size_t>(iy * side + ix - 2);
      ASSERT_EQ(s1.count[k1], s0.count[k0]) << ix << ", " << iy;
      ASSERT_NEAR(s1.sum_x[k1], flow.norm() * s1.count[k1], 1e-9);
      ASSERT_NEAR(s1.sum_y[k1], 0.0, 1e-9);
    }
  }
  EXPECT_NEAR(s1.origin_x / s1.centres, flow.norm(), 1e-12);
}

// Random velocities, moved ballistically: the lagged field (origins and rotations from t,
// neighbours from t') must equal the brute-force sum over all pairs.
TEST(FlowFieldLag, BallisticFramesMatchTheBruteForceLaggedField) {
  std::mt19937_64 rng(8);
  const double box = 36.0;
  const Frame origin = random_frame(500, box, rng);
  Frame later = origin;
  const double tau = 1.7;
  for (std::size_t i = 0; i < later.size(); ++i) {
    Eigen::Vector2d p = origin.position[i] + origin.velocity[i] * tau;
    p.x() -= box * std::floor(p.x() / box);
    p.y() -= box * std::floor(p.y() / box);
    later.position[i] = p;
  }
  FlowField field({.extent = 8.0, .bin = 1.0});
  field.accumulate(origin, later);
  const FlowFieldSums fast = field.total();
  const FlowFieldSums slow = brute_force(field.grid(), origin, later, true);
  for (std::size_t k = 0; k < fast.count.size(); ++k) {
    ASSERT_EQ(fast.count[k], slow.count[k]) << "bin " << k;
    ASSERT_NEAR(fast.sum_x[k], slow.sum_x[k], 1e-10) << "bin " << k;
    ASSERT_NEAR(fast.sum_y[k], slow.sum_y[k], 1e-10) << "bin " << k;
  }
  // Velocities unchanged by ballistic motion: the own velocity at t' is still |v_i(t)|.
  EXPECT_NEAR(fast.origin_x, slow.origin_x, 1e-9);
  FlowField equal({.extent = 8.0, .bin = 1.0});
  equal.accumulate(origin);
  EXPECT_NEAR(fast.origin_x, equal.total().origin_x, 1e-9);
}

/// A counter-rotating pair of Gaussian vortices, psi0 = A (exp(-|r - a|^2 / 2 s^2) -
/// exp(-|r - b|^2 / 2 s^2)), a = (x0, y0) above the axis (psi max, counter-clockwise) and b =
/// (x0, -y0) below it; u = (d psi0 / dy, -d psi0 / dx).
struct VortexPair {
  double x0 = 1.0, y0 = 2.5, s = 1.2, amplitude = 0.1;

  [[nodiscard]] double psi(double x, double y) const {
    const auto g = [this](double dx, double dy) {
      return std::exp(-(dx * dx + dy * dy) / (2 * s * s));
    };
    return amplitude * (g(x - x0, y - y0) - g(x - x0, y + y0));
  }
  [[nodiscard]] Eigen::Vector2d velocity(double x, double y) const {
    const auto g = [this](double dx, double dy) {
      return std::exp(-(dx * dx + dy * dy) / (2 * s * s));
    };
    const double ga = g(x - x0, y - y0);
    const double gb = g(x - x0, y + y0);
    const double s2 = s * s;
    const double dpsi_dx = amplitude * (-(x - x0) / s2 * ga + (x - x0) / s2 * gb);
    const double dpsi_dy = amplitude * (-(y - y0) / s2 * ga + (y + y0) / s2 * gb);
    return {dpsi_dy, -dpsi_dx};
  }
};

TEST(VortexStructure, PrescribedPairOnTheGrid) {
  const VortexPair pair;
  FlowField field({.extent = 10.0, .bin = 0.25});
  const FlowGrid& grid = field.grid();
  std::vector<double> ux(grid.bins());
  std::vector<double> uy(grid.bins());
  for (int iy = 0; iy < grid.side(); ++iy) {
    for (int ix = 0; ix < grid.side(); ++ix) {
      const Eigen::Vector2d u = pair.velocity(grid.centre(ix), grid.centre(iy));
      ux[static_cast<std::size_t>(iy * grid.side() + ix)] = u.x();
      uy[static_cast<std::size_t>(iy * grid.side() + ix)] = u.y();
    }
  }
  const VortexStructure v = vortex_structure(grid, ux, uy);
  ASSERT_TRUE(v.upper.found);
  ASSERT_TRUE(v.lower.found);
  // Sub-bin refinement of a smooth extremum: within a tenth of a bin.
  EXPECT_NEAR(v.upper.x, pair.x0, 0.1 * grid.bin);
  EXPECT_NEAR(v.upper.y, pair.y0, 0.1 * grid.bin);
  EXPECT_NEAR(v.lower.x, pair.x0, 0.1 * grid.bin);
  EXPECT_NEAR(v.lower.y, -pair.y0, 0.1 * grid.bin);
  EXPECT_GT(v.upper.stream_function, 0.0);
  EXPECT_GT(v.upper.vorticity, 0.0);  // counter-clockwise above the axis
  EXPECT_LT(v.lower.vorticity, 0.0);
  // The stream function is recovered (psi0 is ~0 on the boundary) to the discretisation error
  // of the central-difference vorticity, O((h / s)^2) = 4 % of the amplitude.
  double worst = 0.0;
  for (int iy = 0; iy < grid.side(); ++iy) {
    for (int ix = 0; ix < grid.side(); ++ix) {
      const double exact = pair.psi(grid.centre(ix), grid.centre(iy));
      worst = std::max(
          worst,
          std::abs(v.stream_function[static_cast<std::size_t>(iy * grid.side() + ix)] - exact));
    }
  }
  EXPECT_LT(worst, 0.04 * pair.amplitude);
}

// The same pair sampled through the kernel: clusters far apart, each a centre particle (random
// heading phi) with one tracer at a bin centre of the co-moving grid, carrying the prescribed
// flow rotated by phi. The centre's own field then holds the prescribed sample. The centre
// moves at 1e-8 (a direction is all it needs), so a tracer-centred field, which sees that
// centre, gains only 1e-6 of the signal; clusters sit three grid half-diagonals apart, so a
// tracer never sees another cluster. Lab frame: the tiny centre speeds must not be shifted by
// the mean velocity.
TEST(VortexStructure, PrescribedPairThroughTheKernelIsFoundWhereItWasPut) {
  const VortexPair pair{.x0 = 1.0, .y0 = 2.0, .s = 0.8, .amplitude = 0.05};
  const double bin = 0.5;
  FlowField field({.extent = 6.0, .bin = bin, .subtract_mean_velocity = false});
  const FlowGrid& grid = field.grid();
  const double spacing = 3.0 * grid.half_width() * std::sqrt(2.0) + 1.0;
  std::vector<Eigen::Vector2d> tracers;
  for (int iy = 0; iy < grid.side(); ++iy) {
    for (int ix = 0; ix < grid.side(); ++ix) {
      if (ix == grid.half_bins && iy == grid.half_bins) continue;
      tracers.emplace_back(grid.centre(ix), grid.centre(iy));
    }
  }
  const auto per_row =
      static_cast<std::size_t>(std::ceil(std::sqrt(static_cast<double>(tracers.size()))));
  Frame frame;
  frame.box = Eigen::Vector2d::Constant(static_cast<double>(per_row) * spacing);
  std::mt19937_64 rng(9);
  std::uniform_real_distribution<double> heading(0.0, 2 * std::numbers::pi);
  for (std::size_t t = 0; t < tracers.size(); ++t) {
    const double phi = heading(rng);
    Eigen::Matrix2d rotate;  // counter-clockwise by phi: co-moving frame -> lab frame
    rotate << std::cos(phi), -std::sin(phi), std::sin(phi), std::cos(phi);
    const Eigen::Vector2d home{(static_cast<double>(t % per_row) + 0.5) * spacing,
                               (static_cast<double>(t / per_row) + 0.5) * spacing};
    frame.position.push_back(home);
    frame.velocity.push_back(rotate * Eigen::Vector2d(1e-8, 0.0));
    frame.position.push_back(home + rotate * tracers[t]);
    frame.velocity.push_back(rotate * pair.velocity(tracers[t].x(), tracers[t].y()));
  }
  field.accumulate(frame);
  const FlowFieldResult r = field.result();
  const VortexStructure v = vortex_structure(grid, r.u_x, r.u_y);
  ASSERT_TRUE(v.upper.found);
  ASSERT_TRUE(v.lower.found);
  // The field is the prescribed one sampled at bin centres (zero at the origin bin, where the
  // pair's flow is small anyway): the centres come back within a quarter bin.
  EXPECT_NEAR(v.upper.x, pair.x0, 0.25 * bin);
  EXPECT_NEAR(v.upper.y, pair.y0, 0.25 * bin);
  EXPECT_NEAR(v.lower.x, pair.x0, 0.25 * bin);
  EXPECT_NEAR(v.lower.y, -pair.y0, 0.25 * bin);
  EXPECT_GT(v.upper.vorticity, 0.0);
  EXPECT_LT(v.lower.vorticity, 0.0);
}

}  // namespace
}  // namespace gran::analysis
