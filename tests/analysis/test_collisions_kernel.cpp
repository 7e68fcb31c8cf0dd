// Collision-velocity distributions on synthetic collision logs.

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "collision_samples.hpp"
#include "gran/analysis/collision_distribution.hpp"

namespace gran::analysis {
namespace {

using test::elastic_log;

void accumulate_in_blocks(CollisionDistribution& dist,
                          const std::vector<formats::CollisionRecord>& log, std::size_t blocks) {
  const std::size_t size = log.size() / blocks;
  for (std::size_t b = 0; b < blocks; ++b) {
    dist.accumulate(std::span(log).subspan(b * size, size));
  }
}

TEST(CollisionsKernel, ElasticCurvesAreNormalisedWithKnownMoments) {
  // Simpson's rule on [0, 20]: normalisation, <x^2> = 6 and 4, <x> = 4/sqrt(pi).
  const int steps = 4000;
  const double h = 20.0 / steps;
  double n_vc = 0, m2_vc = 0, m1_vc = 0, n_u = 0, m2_u = 0;
  for (int k = 0; k <= steps; ++k) {
    const double x = k * h;
    const double w = (k == 0 || k == steps) ? 1.0 : (k % 2 ? 4.0 : 2.0);
    n_vc += w * elastic_relative_speed_density(x);
    m2_vc += w * x * x * elastic_relative_speed_density(x);
    m1_vc += w * x * elastic_relative_speed_density(x);
    n_u += w * elastic_approach_speed_density(x);
    m2_u += w * x * x * elastic_approach_speed_density(x);
  }
  EXPECT_NEAR(n_vc * h / 3, 1.0, 1e-9);
  EXPECT_NEAR(m2_vc * h / 3, 6.0, 1e-8);
  EXPECT_NEAR(m1_vc * h / 3, 4.0 / std::sqrt(M_PI), 1e-9);
  EXPECT_NEAR(n_u * h / 3, 1.0, 1e-9);
  EXPECT_NEAR(m2_u * h / 3, 4.0, 1e-8);
  EXPECT_NEAR(elastic_relative_speed_cdf(30.0), 1.0, 1e-12);
  EXPECT_NEAR(elastic_approach_speed_cdf(30.0), 1.0, 1e-12);
}

// Hand-checked: T = 4, so v_c = 2 -> x = 1 and u = 1 -> x = 0.5; one collision beyond x_max.
TEST(CollisionsKernel, HandCheckedBinsAndMoments) {
  CollisionDistribution dist({4.0, 0.25, 2.0});
  std::vector<formats::CollisionRecord> log(4);
  for (auto& r : log) {
    r.relative_speed = 2.0;
    r.approach_speed = 1.0;
  }
  log[3].relative_speed = 10.0;  // x = 5 >= x_max
  dist.accumulate(log);
  const auto vc = dist.relative_speed();
  const auto u = dist.approach_speed();
  ASSERT_EQ(dist.bins(), 8u);
  EXPECT_DOUBLE_EQ(vc.density[4], 3.0 / (4 * 0.25));
  EXPECT_DOUBLE_EQ(vc.overflow_fraction, 0.25);
  EXPECT_DOUBLE_EQ(u.density[2], 4.0 / (4 * 0.25));
  EXPECT_DOUBLE_EQ(u.overflow_fraction, 0.0);
  EXPECT_DOUBLE_EQ(dist.mean_square_relative_speed().mean, (3 * 1.0 + 25.0) / 4);
  EXPECT_DOUBLE_EQ(dist.mean_square_approach_speed().mean, 0.25);
  EXPECT_TRUE(std::isnan(vc.error[4]));  // one block: no error bar
}

// 2e5 collisions sampled from the elastic law, 10 blocks. Every bin within 5 of its block
// standard errors (plus 1e-3 absolute for bins with few counts) of the bin-averaged elastic
// curve; <v_c^2>/T within 5 standard errors of 6 and <u^2>/T of 4; the Hellinger distance
// below 3 sqrt(bins / (8 n)) (its typical size for a sample of the curve itself). The same
// log scaled with a temperature 20 % off must fail the distance test by a wide margin.
TEST(CollisionsKernel, ElasticSampleMatchesElasticCurve) {
  const double t = 2.5;
  const auto log = elastic_log(200000, t, 7);
  CollisionDistribution dist({t, 0.1, 8.0});
  accumulate_in_blocks(dist, log, 10);
  const double n = static_cast<double>(dist.collisions());
  for (const auto& h : {dist.relative_speed(), dist.approach_speed()}) {
    for (std::size_t b = 0; b < dist.bins(); ++b) {
      EXPECT_NEAR(h.density[b], h.elastic[b], 5 * h.error[b] + 1e-3) << "bin " << b;
    }
    EXPECT_LT(h.hellinger, 3 * std::sqrt(static_cast<double>(dist.bins()) / (8 * n)));
  }
  const auto vc2 = dist.mean_square_relative_speed();
  const auto u2 = dist.mean_square_approach_speed();
  EXPECT_NEAR(vc2.mean, 6.0, 5 * vc2.error);
  EXPECT_NEAR(u2.mean, 4.0, 5 * u2.error);
  EXPECT_NEAR(dist.mean_relative_speed().mean, 4.0 / std::sqrt(M_PI),
              5 * dist.mean_relative_speed().error);

  CollisionDistribution wrong({1.2 * t, 0.1, 8.0});
  accumulate_in_blocks(wrong, log, 10);
  EXPECT_GT(wrong.relative_speed().hellinger,
            10 * std::sqrt(static_cast<double>(dist.bins()) / (8 * n)));
}

TEST(CollisionsKernel, RejectsBadParameters) {
  EXPECT_THROW(CollisionDistribution({0.0, 0.1, 8.0}), std::invalid_argument);
  EXPECT_THROW(CollisionDistribution({1.0, -0.1, 8.0}), std::invalid_argument);
  EXPECT_THROW(CollisionDistribution({1.0, 0.1, 0.05}), std::invalid_argument);
  CollisionDistribution dist({1.0, 0.1, 8.0});
  std::vector<formats::CollisionRecord> bad(1);
  bad[0].relative_speed = std::nan("");
  EXPECT_THROW(dist.accumulate(bad), std::invalid_argument);
}

}  // namespace
}  // namespace gran::analysis
