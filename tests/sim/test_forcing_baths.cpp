// The three heat baths on plain velocity arrays (no engine): who gets changed, by how much,
// with what distribution, and that the booked energy is the exact kinetic-energy change.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <set>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

#include "array_forcing_context.hpp"
#include "gran/formats/parameter_keys.hpp"
#include "gran/sim/accelerated_bath.hpp"
#include "gran/sim/boltzmann_bath.hpp"
#include "gran/sim/forcing_factory.hpp"
#include "gran/sim/particle_forecast.hpp"
#include "gran/sim/white_noise_bath.hpp"

namespace {

using Eigen::Vector2d;
using gran::sim::AcceleratedBath;
using gran::sim::BoltzmannBath;
using gran::sim::WhiteNoiseBath;
using gran::sim::testing::ArrayForcingContext;
namespace keys = gran::formats::parameter_keys;

/// Gaussian velocities at temperature T (each component variance T).
void thermalise(ArrayForcingContext& ctx, double temperature, std::uint64_t seed) {
  gran::sim::Rng rng(seed, gran::sim::RngStream::initial_state);
  for (auto& v : ctx.velocities) {
    v = std::sqrt(temperature) * Vector2d{rng.normal(), rng.normal()};
  }
}

/// Pearson chi-square of counts against equal expected counts.
double chi_square_uniform(const std::vector<double>& counts) {
  double total = 0.0;
  for (double c : counts) total += c;
  const double expected = total / static_cast<double>(counts.size());
  double chi2 = 0.0;
  for (double c : counts) chi2 += (c - expected) * (c - expected) / expected;
  return chi2;
}

/// Histogram of angles in [0, 2 pi) in `bins` equal bins.
void add_angle(std::vector<double>& histogram, const Vector2d& direction) {
  double phi = std::atan2(direction.y(), direction.x());
  if (phi < 0.0) phi += 2.0 * std::numbers::pi;
  const auto bins = histogram.size();
  auto bin = static_cast<std::size_t>(phi / (2.0 * std::numbers::pi) * static_cast<double>(bins));
  histogram[std::min(bin, bins - 1)] += 1.0;
}

// Chi-square thresholds: for 31 degrees of freedom the 99.9 % quantile is 61.1; for 7, 24.3.
// With fixed seeds a correct implementation passes; a biased choice or direction (e.g. never
// picking the last index, or angles in [0, pi)) exceeds them by orders of magnitude.
constexpr double chi2_999_dof31 = 61.1;
constexpr double chi2_999_dof7 = 24.3;

// ---------------------------------------------------------------------------------------------
// White noise

TEST(WhiteNoiseBath, KicksTwoDistinctOthersByExactlyDv) {
  ArrayForcingContext ctx(12, 1);
  thermalise(ctx, 1.0, 2);
  WhiteNoiseBath bath(0.8);
  bath.start(ctx);
  for (int c = 0; c < 2000; ++c) {
    const std::size_t i = static_cast<std::size_t>(c) % 12;
    const std::size_t j = (i + 1 + static_cast<std::size_t>(c) % 11) % 12;
    const auto before = ctx.velocities;
    ctx.touched.clear();
    bath.after_collision(ctx, i, j);
    ASSERT_EQ(ctx.touched.size(), 2u);
    for (std::size_t k : ctx.touched) {
      EXPECT_NE(k, i);
      EXPECT_NE(k, j);
      EXPECT_NEAR((ctx.velocities[k] - before[k]).norm(), 0.8, 1e-12);
    }
  }
}

TEST(WhiteNoiseBath, ChoosesTheOthersUniformly) {
  // 40000 collisions of the pair (3, 7) among N = 10: each of the 8 others is kicked with
  // probability 1/4 per collision; chi-square over the 8 counts (7 degrees of freedom).
  ArrayForcingContext ctx(10, 3);
  WhiteNoiseBath bath(1.0);
  std::vector<double> counts(10, 0.0);
  for (int c = 0; c < 40000; ++c) {
    ctx.touched.clear();
    bath.after_collision(ctx, 3, 7);
    for (std::size_t k : ctx.touched) counts[k] += 1.0;
  }
  EXPECT_EQ(counts[3], 0.0);
  EXPECT_EQ(counts[7], 0.0);
  std::vector<double> others;
  for (std::size_t k = 0; k < 10; ++k) {
    if (k != 3 && k != 7) others.push_back(counts[k]);
  }
  EXPECT_LT(chi_square_uniform(others), chi2_999_dof7);
}

TEST(WhiteNoiseBath, KickDirectionsAreUniform) {
  // 50000 kicks binned in 32 angular bins (31 degrees of freedom).
  ArrayForcingContext ctx(6, 4);
  WhiteNoiseBath bath(1.0);
  std::vector<double> histogram(32, 0.0);
  for (int c = 0; c < 25000; ++c) {
    const auto before = ctx.velocities;
    ctx.touched.clear();
    bath.after_collision(ctx, 0, 1);
    for (std::size_t k : ctx.touched) add_angle(histogram, ctx.velocities[k] - before[k]);
  }
  EXPECT_LT(chi_square_uniform(histogram), chi2_999_dof31);
}

TEST(WhiteNoiseBath, BooksTheExactEnergyChangeAndDvSquaredOverTwoOnAverage) {
  // 100000 collisions = 200000 kicks with dv = 1 into 400 particles starting at T = 1 (the
  // kicks heat the gas as it goes; that does not matter: the cross term m v . dv r_hat has zero
  // mean for any v). The booked energy must equal the kinetic-energy change to rounding
  // (relative 1e-10); the mean per kick must be dv^2/2 within 5 standard errors, the error
  // measured from the per-collision spread (collisions are independent given the velocities).
  ArrayForcingContext ctx(400, 5);
  thermalise(ctx, 1.0, 6);
  const double dv = 1.0;
  WhiteNoiseBath bath(dv);
  const double initial = ctx.kinetic_energy();
  double sum = 0.0;
  double sum_squares = 0.0;
  const int collisions = 100000;
  for (int c = 0; c < collisions; ++c) {
    const std::size_t i = static_cast<std::size_t>(c) % 400;
    const double booked_before = ctx.injected;
    bath.after_collision(ctx, i, (i + 1) % 400);
    const double per_collision = ctx.injected - booked_before;
    sum += per_collision;
    sum_squares += per_collision * per_collision;
  }
  EXPECT_NEAR(ctx.injected, ctx.kinetic_energy() - initial, 1e-10 * ctx.kinetic_energy());
  const double mean_per_kick = sum / (2.0 * collisions);
  const double variance = sum_squares / collisions - (sum / collisions) * (sum / collisions);
  const double standard_error = std::sqrt(variance / collisions) / 2.0;
  EXPECT_NEAR(mean_per_kick, 0.5 * dv * dv, 5.0 * standard_error);
  EXPECT_LT(standard_error, 0.05);  // the check has teeth
}

TEST(WhiteNoiseBath, RemoveDriftConservesMomentumExactly) {
  ArrayForcingContext ctx(50, 7);
  thermalise(ctx, 1.0, 8);
  WhiteNoiseBath free_bath(1.0, false);
  WhiteNoiseBath drift_free(1.0, true);
  const Vector2d p0 = ctx.momentum();
  const double e0 = ctx.kinetic_energy();
  ArrayForcingContext drifting = ctx;
  for (int c = 0; c < 5000; ++c) {
    drift_free.after_collision(ctx, 0, 1);
    free_bath.after_collision(drifting, 0, 1);
  }
  // Sums of 5000 pairs of opposite kicks of size 1: rounding only.
  EXPECT_LT((ctx.momentum() - p0).norm(), 1e-11);
  // Without it the momentum random-walks: |dP| ~ sqrt(10000) = 100.
  EXPECT_GT((drifting.momentum() - p0).norm(), 10.0);
  EXPECT_NEAR(ctx.injected, ctx.kinetic_energy() - e0, 1e-10 * ctx.kinetic_energy());
}

TEST(WhiteNoiseBath, ParametersAndBadInput) {
  const WhiteNoiseBath bath(3.9, true, 30.0);
  const auto parameters = bath.parameters();
  EXPECT_EQ(std::get<double>(parameters.at(std::string(keys::forcing_kick))), 3.9);
  EXPECT_EQ(std::get<std::int64_t>(parameters.at(std::string(keys::forcing_remove_drift))), 1);
  EXPECT_EQ(std::get<double>(parameters.at(std::string(keys::forcing_target_temperature))), 30.0);
  EXPECT_EQ(WhiteNoiseBath(1.0).parameters().count(std::string(keys::forcing_target_temperature)),
            0u);
  for (double bad : {0.0, -1.0, std::numeric_limits<double>::infinity(),
                     std::numeric_limits<double>::quiet_NaN()}) {
    try {
      WhiteNoiseBath rejected(bad);
      ADD_FAILURE() << "kick " << bad << " accepted";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("--kick"), std::string::npos) << e.what();
    }
  }
  ArrayForcingContext tiny(3, 1);
  WhiteNoiseBath ok(1.0);
  EXPECT_THROW(ok.start(tiny), std::invalid_argument);
}

TEST(WhiteNoiseBath, SameSeedSameKicks) {
  ArrayForcingContext a(30, 11);
  ArrayForcingContext b(30, 11);
  WhiteNoiseBath bath(0.5);
  for (int c = 0; c < 1000; ++c) {
    bath.after_collision(a, 4, 9);
    bath.after_collision(b, 4, 9);
  }
  EXPECT_EQ(a.velocities, b.velocities);
  EXPECT_EQ(a.random.state(), b.random.state());
}

/// Runs two copies of a bath side by side with the same colliders, one with a
/// ParticleForecast before every collision as the engine's look-ahead runs it, one without:
/// the changes must be the same (the forecast draws from a copy of the stream). Returns, for
/// d = 1, 2, 3, the fraction of hints d collisions ahead that named exactly the particles
/// changed then.
std::vector<double> check_forecast(gran::sim::Forcing& hinted_bath, gran::sim::Forcing& plain_bath,
                                   std::size_t n) {
  struct Hint {
    int collisions_ahead;
    std::set<std::size_t> particles;
  };
  ArrayForcingContext hinted(n, 13);
  ArrayForcingContext plain(n, 13);
  gran::sim::ParticleForecast forecast;
  constexpr std::size_t collisions = 20000;
  std::vector<std::set<std::size_t>> changed(collisions);
  std::vector<std::vector<Hint>> hints(collisions);
  for (std::size_t c = 0; c < collisions; ++c) {
    const std::size_t i = c % n;
    const std::size_t j = (7 * c + 3) % n == i ? (i + 1) % n : (7 * c + 3) % n;
    hinted.touched.clear();
    forecast.step(hinted_bath, n, hinted.rng(),
                  [&](std::span<const std::size_t> particles, int collisions_ahead) {
                    hints[c].push_back({collisions_ahead,
                                        std::set<std::size_t>(particles.begin(), particles.end())});
                  });
    hinted_bath.after_collision(hinted, i, j);
    plain_bath.after_collision(plain, i, j);
    changed[c] = hinted.touched;
  }
  EXPECT_EQ(hinted.velocities, plain.velocities);
  EXPECT_EQ(hinted.random.state(), plain.random.state());
  EXPECT_DOUBLE_EQ(hinted.injected, plain.injected);
  std::vector<double> given(4, 0.0);
  std::vector<double> right(4, 0.0);
  for (std::size_t c = 0; c < collisions; ++c) {
    EXPECT_EQ(hints[c].size(), 3u);
    for (const auto& hint : hints[c]) {
      const auto d = static_cast<std::size_t>(hint.collisions_ahead);
      if (d < 1 || d > 3) {
        ADD_FAILURE() << "a hint " << d << " collisions ahead";
        return {};
      }
      if (c + d >= collisions) continue;
      given[d] += 1.0;
      right[d] += hint.particles == changed[c + d] ? 1.0 : 0.0;
    }
  }
  return {right[1] / given[1], right[2] / given[2], right[3] / given[3]};
}

/// next_touched() on a copy of the stream against the collision itself, for `collisions`
/// collisions of (i, j) = (c mod n, c + 1 mod n): it must name exactly the particles changed
/// and leave the copy where the collision leaves the stream - for a bath that avoids the
/// colliders, whenever the forecast names neither (the bath then has none to avoid). Returns
/// how many collisions were compared.
std::size_t check_next_touched(gran::sim::Forcing& bath, std::size_t n, std::size_t collisions,
                               bool avoids_colliders) {
  ArrayForcingContext ctx(n, 21);
  std::size_t compared = 0;
  for (std::size_t c = 0; c < collisions; ++c) {
    const std::size_t i = c % n;
    const std::size_t j = (c + 1) % n;
    gran::sim::Rng copy = ctx.rng();
    std::vector<std::size_t> touched{n};  // cleared by next_touched
    EXPECT_TRUE(bath.next_touched(copy, n, touched));
    ctx.touched.clear();
    bath.after_collision(ctx, i, j);
    if (avoids_colliders && (std::find(touched.begin(), touched.end(), i) != touched.end() ||
                             std::find(touched.begin(), touched.end(), j) != touched.end())) {
      continue;
    }
    ++compared;
    EXPECT_EQ(std::set<std::size_t>(touched.begin(), touched.end()), ctx.touched) << c;
    EXPECT_EQ(copy.state(), ctx.random.state()) << c;
  }
  return compared;
}

TEST(Forcing, NextTouchedMakesTheDrawsOfTheCollision) {
  // At N = 50 about one collision in 12 has a white-noise draw hit a collider; the rest must
  // all agree, and at least 80 % are compared (binomial mean 92 %, spread 1 %).
  for (const bool remove_drift : {false, true}) {
    SCOPED_TRACE(remove_drift ? "white noise, remove drift" : "white noise");
    WhiteNoiseBath bath(0.5, remove_drift);
    EXPECT_GT(check_next_touched(bath, 50, 2000, true), 1600u);
  }
  for (const std::int64_t k : {std::int64_t{1}, std::int64_t{3}}) {
    SCOPED_TRACE("Boltzmann, K = " + std::to_string(k));
    BoltzmannBath bath(k, 1.5);
    EXPECT_EQ(check_next_touched(bath, 50, 2000, false), 2000u);  // it avoids nobody
  }
  // Baths that change the colliders alone forecast nothing and draw nothing.
  AcceleratedBath accelerated(1.0);
  gran::sim::NoForcing none;
  for (const gran::sim::Forcing* bath : {static_cast<const gran::sim::Forcing*>(&accelerated),
                                         static_cast<const gran::sim::Forcing*>(&none)}) {
    gran::sim::Rng rng(5, gran::sim::RngStream::forcing);
    const auto before = rng.state();
    std::vector<std::size_t> touched;
    EXPECT_FALSE(bath->next_touched(rng, 10, touched)) << bath->name();
    EXPECT_EQ(rng.state(), before) << bath->name();
  }
}

TEST(WhiteNoiseBath, ForetellsWhomItWillKickWithoutChangingTheKicks) {
  // The kicks must be the same with and without hints, also at N = 6, where nearly every
  // collision draws again to avoid a collider. At N = 1000 a hint d collisions ahead is wrong
  // only if one of the d + 1 collisions it spans drew again to avoid a collider (probability
  // about 4/N each; the redraw of k2 == k1 is foreseen, as it depends on the stream alone):
  // about 1.6 % for d = 3. 95 % right leaves room for that (a binomial spread of 0.1 %) and
  // fails any misaligned forecast (about 0.1 % right).
  for (const std::size_t n : {std::size_t{6}, std::size_t{1000}}) {
    for (const bool remove_drift : {false, true}) {
      SCOPED_TRACE("N = " + std::to_string(n) + (remove_drift ? ", remove drift" : ""));
      WhiteNoiseBath hinted(0.5, remove_drift);
      WhiteNoiseBath plain(0.5, remove_drift);
      const std::vector<double> right = check_forecast(hinted, plain, n);
      ASSERT_EQ(right.size(), 3u);
      if (n < 1000) continue;
      for (std::size_t d = 1; d <= 3; ++d) EXPECT_GT(right[d - 1], 0.95) << d << " ahead";
    }
  }
  // A bath that changes the colliders alone gets no forecast.
  AcceleratedBath accelerated(1.0);
  ArrayForcingContext ctx(10, 1);
  gran::sim::ParticleForecast forecast;
  int hints = 0;
  for (int c = 0; c < 5; ++c) {
    forecast.step(accelerated, 10, ctx.rng(), [&](std::span<const std::size_t>, int) { ++hints; });
    accelerated.after_collision(ctx, 0, 1);
  }
  EXPECT_EQ(hints, 0);
}

// ---------------------------------------------------------------------------------------------
// Accelerated

TEST(AcceleratedBath, StartGivesEveryParticleMagnitudeAInUniformDirections) {
  ArrayForcingContext ctx(20000, 12);
  AcceleratedBath bath(0.25);
  EXPECT_TRUE(bath.uses_acceleration());
  bath.start(ctx);
  std::vector<double> histogram(32, 0.0);
  for (const auto& a : ctx.accelerations) {
    EXPECT_NEAR(a.norm(), 0.25, 1e-15);
    add_angle(histogram, a);
  }
  EXPECT_LT(chi_square_uniform(histogram), chi2_999_dof31);
  EXPECT_EQ(ctx.injected, 0.0);
  for (const auto& v : ctx.velocities) EXPECT_EQ(v, Vector2d::Zero());
}

TEST(AcceleratedBath, RedrawsOnlyThePartners) {
  ArrayForcingContext ctx(10, 13);
  thermalise(ctx, 1.0, 14);
  AcceleratedBath bath(2.0);
  bath.start(ctx);
  const auto velocities = ctx.velocities;
  for (int c = 0; c < 100; ++c) {
    const auto before = ctx.accelerations;
    ctx.touched.clear();
    bath.after_collision(ctx, 2, 5);
    EXPECT_EQ(ctx.touched, (std::set<std::size_t>{2, 5}));
    EXPECT_NE(ctx.accelerations[2], before[2]);
    EXPECT_NEAR(ctx.accelerations[5].norm(), 2.0, 1e-15);
  }
  EXPECT_EQ(ctx.velocities, velocities);  // no velocity jumps: the engine books the work
  EXPECT_EQ(ctx.injected, 0.0);
  EXPECT_THROW(AcceleratedBath(0.0), std::invalid_argument);
  EXPECT_EQ(std::get<double>(bath.parameters().at(std::string(keys::forcing_acceleration))), 2.0);
}

TEST(AcceleratedBath, AtProbabilityOneDrawsOnlyTheTwoAnglesAsWithoutTheOption) {
  // P = 1 must consume the forcing stream as the bath did before --redraw-probability existed
  // (two angles per collision, i then j), so that old runs and resumed files are unchanged.
  ArrayForcingContext ctx(10, 21);
  AcceleratedBath bath(1.5, 1.0);
  bath.start(ctx);
  for (int c = 0; c < 50; ++c) {
    gran::sim::Rng expected(ctx.rng().state());
    const double phi_i = expected.angle();
    const double phi_j = expected.angle();
    bath.after_collision(ctx, 3, 7);
    EXPECT_EQ(ctx.accelerations[3], 1.5 * Vector2d(std::cos(phi_i), std::sin(phi_i)));
    EXPECT_EQ(ctx.accelerations[7], 1.5 * Vector2d(std::cos(phi_j), std::sin(phi_j)));
    ASSERT_EQ(ctx.rng().state(), expected.state()) << "collision " << c;
  }
}

TEST(AcceleratedBath, RedrawsEachPartnerWithProbabilityP) {
  // M collisions of the pair (2, 5) at P = 1/4: each partner's direction changes in a fraction
  // P of its 2M chances, both at once in P^2 of the M collisions (independent draws). A redraw
  // always shows (a new angle equals the old one with probability ~2^-53). Binomial standard
  // errors: sqrt(P (1 - P) / 2M) = 0.0022 and sqrt(P^2 (1 - P^2) / M) = 0.0017; the bounds are
  // 5 of them (fixed seed; a wrong rule, e.g. u > P, one u for both or P^2 per partner, misses
  // by more than 0.06).
  constexpr double p = 0.25;
  constexpr int collisions = 20000;
  ArrayForcingContext ctx(10, 22);
  AcceleratedBath bath(2.0, p);
  bath.start(ctx);
  int changed = 0, both = 0;
  for (int c = 0; c < collisions; ++c) {
    const Vector2d before_i = ctx.accelerations[2], before_j = ctx.accelerations[5];
    ctx.touched.clear();
    bath.after_collision(ctx, 2, 5);
    const bool i = ctx.accelerations[2] != before_i, j = ctx.accelerations[5] != before_j;
    changed += int{i} + int{j};
    both += int{i && j};
    EXPECT_NEAR(ctx.accelerations[2].norm(), 2.0, 1e-15);
    for (const std::size_t k : ctx.touched) EXPECT_TRUE(k == 2 || k == 5) << k;
  }
  EXPECT_NEAR(changed / (2.0 * collisions), p, 5 * 0.0022);
  EXPECT_NEAR(both / static_cast<double>(collisions), p * p, 5 * 0.0017);
  EXPECT_EQ(std::get<double>(bath.parameters().at(std::string(keys::forcing_redraw_probability))),
            p);
}

TEST(AcceleratedBath, RedrawProbabilityOutsideZeroToOneIsRefusedNamingTheOption) {
  for (double bad :
       {0.0, -0.5, 1.0 + 1e-12, 2.0, std::nan(""), std::numeric_limits<double>::infinity()}) {
    try {
      AcceleratedBath bath(1.0, bad);
      ADD_FAILURE() << "accepted P = " << bad;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("--redraw-probability"), std::string::npos) << e.what();
    }
  }
  EXPECT_NO_THROW(AcceleratedBath(1.0, 1e-9));
  EXPECT_EQ(std::get<double>(AcceleratedBath(1.0).parameters().at(
                std::string(keys::forcing_redraw_probability))),
            1.0);  // stored for every accelerated run
}

// ---------------------------------------------------------------------------------------------
// Boltzmann

TEST(BoltzmannBath, RedrawsKDistinctParticlesAndBooksExactly) {
  ArrayForcingContext ctx(40, 15);
  thermalise(ctx, 3.0, 16);
  BoltzmannBath bath(5, 1.5);
  bath.start(ctx);
  const double initial = ctx.kinetic_energy();
  for (int c = 0; c < 3000; ++c) {
    ctx.touched.clear();
    bath.after_collision(ctx, 0, 1);
    EXPECT_EQ(ctx.touched.size(), 5u);
  }
  EXPECT_NEAR(ctx.injected, ctx.kinetic_energy() - initial, 1e-10 * initial);
}

TEST(BoltzmannBath, DrawsAreMaxwellianAtTheBathTemperature) {
  // 200000 velocity components drawn at T_b = 2.5 from a gas at T = 10: mean 0 and variance
  // T_b within 5 standard errors (sqrt(T_b / n) and T_b sqrt(2 / n)); Kolmogorov-Smirnov
  // distance to the normal CDF below 1.95 / sqrt(n) (the 0.1 % critical value).
  const double tb = 2.5;
  ArrayForcingContext ctx(2, 17);
  BoltzmannBath bath(1, tb);
  std::vector<double> components;
  for (int c = 0; c < 100000; ++c) {
    ctx.velocities.assign(2, Vector2d{std::sqrt(10.0), -std::sqrt(10.0)});
    ctx.touched.clear();
    bath.after_collision(ctx, 0, 1);
    const std::size_t k = *ctx.touched.begin();
    components.push_back(ctx.velocities[k].x());
    components.push_back(ctx.velocities[k].y());
  }
  const auto n = static_cast<double>(components.size());
  double mean = 0.0;
  for (double x : components) mean += x;
  mean /= n;
  double variance = 0.0;
  for (double x : components) variance += (x - mean) * (x - mean);
  variance /= n - 1.0;
  EXPECT_NEAR(mean, 0.0, 5.0 * std::sqrt(tb / n));
  EXPECT_NEAR(variance, tb, 5.0 * tb * std::sqrt(2.0 / n));
  std::sort(components.begin(), components.end());
  double distance = 0.0;
  for (std::size_t k = 0; k < components.size(); ++k) {
    const double cdf = 0.5 * std::erfc(-components[k] / std::sqrt(2.0 * tb));
    distance = std::max({distance, std::abs(cdf - static_cast<double>(k) / n),
                         std::abs(cdf - static_cast<double>(k + 1) / n)});
  }
  EXPECT_LT(distance, 1.95 / std::sqrt(n));
}

TEST(BoltzmannBath, ChoosesParticlesUniformly) {
  // K = 3 of N = 8, 20000 collisions: every particle (the colliders included) is picked with
  // probability 3/8; chi-square over the 8 counts.
  ArrayForcingContext ctx(8, 18);
  BoltzmannBath bath(3, 1.0);
  std::vector<double> counts(8, 0.0);
  for (int c = 0; c < 20000; ++c) {
    ctx.touched.clear();
    bath.after_collision(ctx, 0, 1);
    for (std::size_t k : ctx.touched) counts[k] += 1.0;
  }
  EXPECT_LT(chi_square_uniform(counts), chi2_999_dof7);
}

TEST(BoltzmannBath, ForetellsWhomItWillRedrawWithoutChangingTheRedraws) {
  // The bath never avoids a particle, so its forecast is exact: every hint right, for K = 1
  // and for K = 3 (distinct picks), with the same velocities as without hints.
  for (const std::int64_t k : {std::int64_t{1}, std::int64_t{3}}) {
    SCOPED_TRACE("K = " + std::to_string(k));
    BoltzmannBath hinted(k, 1.5);
    BoltzmannBath plain(k, 1.5);
    const std::vector<double> right = check_forecast(hinted, plain, 500);
    ASSERT_EQ(right.size(), 3u);
    for (std::size_t d = 1; d <= 3; ++d) EXPECT_EQ(right[d - 1], 1.0) << d << " ahead";
  }
}

TEST(BoltzmannBath, ParametersAndBadInput) {
  const BoltzmannBath bath(2, 1.05);
  const auto parameters = bath.parameters();
  EXPECT_EQ(std::get<std::int64_t>(parameters.at(std::string(keys::forcing_bath_particles))), 2);
  EXPECT_EQ(std::get<double>(parameters.at(std::string(keys::forcing_bath_temperature))), 1.05);
  try {
    BoltzmannBath rejected(0, 1.0);
    ADD_FAILURE() << "K = 0 accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("--bath-particles"), std::string::npos);
  }
  try {
    BoltzmannBath rejected(1, -1.0);
    ADD_FAILURE() << "T_b = -1 accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("--bath-temperature"), std::string::npos);
  }
  ArrayForcingContext small(4, 1);
  BoltzmannBath too_many(5, 1.0);
  EXPECT_THROW(too_many.start(small), std::invalid_argument);
}

// ---------------------------------------------------------------------------------------------
// Options to baths

/// The message of the std::invalid_argument that validate_forcing throws ("" if none).
std::string rejection(const gran::sim::ForcingConfig& config) {
  try {
    gran::sim::validate_forcing(config);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST(ForcingFactory, BuildsEachBathFromItsOptions) {
  gran::sim::ForcingConfig config;
  EXPECT_EQ(gran::sim::make_forcing(config)->name(), "none");
  config.model = "white-noise";
  config.kick = 0.7;
  EXPECT_EQ(gran::sim::make_forcing(config)->name(), "white-noise");
  config = {};
  config.model = "accelerated";
  config.acceleration = 1.0;
  EXPECT_TRUE(gran::sim::make_forcing(config)->uses_acceleration());
  config = {};
  config.model = "boltzmann";
  config.bath_temperature = 1.0;
  config.bath_particles = 3;
  const auto bath = gran::sim::make_forcing(config);
  EXPECT_EQ(
      std::get<std::int64_t>(bath->parameters().at(std::string(keys::forcing_bath_particles))), 3);
}

TEST(ForcingFactory, ValidationNamesTheOffendingOption) {
  gran::sim::ForcingConfig config;
  EXPECT_EQ(rejection(config), "");
  config.model = "jiggle";
  EXPECT_NE(rejection(config).find("--forcing"), std::string::npos);
  config.model = "white-noise";
  EXPECT_NE(rejection(config).find("--target-temperature"), std::string::npos);  // neither
  config.kick = 1.0;
  config.target_temperature = 30.0;
  EXPECT_NE(rejection(config).find("not both"), std::string::npos);
  config.target_temperature = 0.0;
  EXPECT_EQ(rejection(config), "");
  config.kick = -1.0;
  EXPECT_NE(rejection(config).find("--kick"), std::string::npos);
  config.kick = 0.0;
  config.target_temperature = -3.0;
  EXPECT_NE(rejection(config).find("--target-temperature"), std::string::npos);
  config = {};
  config.model = "accelerated";
  EXPECT_NE(rejection(config).find("--acceleration"), std::string::npos);
  config.acceleration = 1.0;
  config.kick = 1.0;  // another bath's option
  EXPECT_NE(rejection(config).find("--kick: not used by --forcing accelerated"), std::string::npos);
  config.kick = 0.0;
  config.redraw_probability = 1.5;
  EXPECT_NE(rejection(config).find("--redraw-probability"), std::string::npos);
  config.redraw_probability = 0.5;
  EXPECT_EQ(rejection(config), "");
  config.model = "boltzmann";
  config.acceleration = 0.0;
  config.bath_temperature = 1.0;
  EXPECT_NE(rejection(config).find("--redraw-probability: not used by --forcing boltzmann"),
            std::string::npos);
  config = {};
  config.model = "boltzmann";
  config.bath_temperature = 1.0;
  config.bath_particles = 0;
  EXPECT_NE(rejection(config).find("--bath-particles"), std::string::npos);
  config = {};
  config.bath_temperature = 2.0;
  EXPECT_NE(rejection(config).find("--bath-temperature: not used by --forcing none"),
            std::string::npos);
}

}  // namespace
