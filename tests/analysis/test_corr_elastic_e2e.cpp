// End to end on a real gran-sim run: elastic hard disks at nu = 0.5 in equilibrium (no
// forcing), with a collision log. The trajectory is made by the ctest fixture
// corr_elastic_run (tests/analysis/CMakeLists.txt); its path comes in GRAN_ELASTIC_RUN.
//
// Physics: in equilibrium positions and velocities are independent, so
//  - both correlation functions vanish at every r (up to the -T/(N-1) per component that fixed
//    total momentum imposes, far below the error bars here);
//  - collisions follow the elastic molecular-chaos laws exactly (no assumption of chaos is
//    needed in equilibrium).

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <sstream>

#include "analysis_files.hpp"
#include "gran/analysis/collisions_run.hpp"
#include "gran/analysis/corr_run.hpp"

namespace gran::analysis {
namespace {

// Each bin's value over its block error is t-distributed with blocks - 1 = 9 degrees of
// freedom: P(|t| > 3) = 1.5 %, P(|t| > 7) = 6e-5. Test: at most 10 % of the bins beyond 3
// errors and none beyond 7 (a real correlation of the size seen in driven gases, ~0.1 T at
// contact with errors ~0.01 T here, fails both).
TEST(CorrElasticEndToEnd, CorrelationsVanishWithinErrors) {
  test::TempDir dir;
  CorrConfig config;
  config.inputs = {GRAN_ELASTIC_RUN};
  config.output = dir / "corr.csv";
  config.dr = 0.5;
  config.frames = "2:";
  config.blocks = 10;
  std::ostringstream summary;
  run_corr(config, summary);
  std::printf("%s", summary.str().c_str());
  const auto table = test::read_csv(config.output).at("run0/correlation");
  int checked = 0;
  int beyond3 = 0;
  double worst = 0.0;
  for (const char* name : {"par_over_T", "perp_over_T"}) {
    const auto& value = table.columns.at(name);
    const auto& error = table.columns.at(std::string(name) + "_error");
    const auto& pairs = table.columns.at("pairs");
    for (std::size_t b = 0; b < value.size(); ++b) {
      if (pairs[b] < 10.0) continue;  // r < sigma: no pairs
      ASSERT_TRUE(std::isfinite(value[b]) && std::isfinite(error[b]) && error[b] > 0.0)
          << name << " bin " << b;
      const double z = std::abs(value[b]) / error[b];
      worst = std::max(worst, z);
      ++checked;
      if (z > 3.0) ++beyond3;
      EXPECT_LT(z, 7.0) << name << " r = " << table.columns.at("r")[b] << ": " << value[b] << " +- "
                        << error[b];
    }
  }
  std::printf("corr: %d bins, %d beyond 3 errors, worst %.2f errors\n", checked, beyond3, worst);
  EXPECT_GT(checked, 20);
  EXPECT_LE(beyond3, checked / 10);
}

// The collision-velocity histograms against the elastic curves: every bin within 5 block
// errors (+1e-3 for the nearly empty tail bins), <v_c^2>/T within 5 errors of 6 and
// <u^2>/T of 4, and the Hellinger distance below 3 sqrt(bins / (8 n)), three times its typical
// size for a sample of the elastic law itself (the synthetic test shows 20 % off in T fails).
TEST(CorrElasticEndToEnd, CollisionVelocitiesFollowTheElasticLaw) {
  test::TempDir dir;
  CollisionsConfig config;
  config.inputs = {GRAN_ELASTIC_RUN};
  config.output = dir / "collisions.csv";
  std::ostringstream summary;
  run_collisions(config, summary);
  std::printf("%s", summary.str().c_str());
  const auto table = test::read_csv(config.output).at("run0/collisions");
  const double n = std::stod(table.attributes.at("collisions_used"));
  const double bins = static_cast<double>(table.columns.at("x").size());
  EXPECT_GT(n, 2e4);
  for (const char* key : {"vc", "u"}) {
    const auto& p = table.columns.at(std::string("p_") + key);
    const auto& e = table.columns.at(std::string("p_") + key + "_error");
    const auto& q = table.columns.at(std::string("p_") + key + "_elastic");
    for (std::size_t b = 0; b < p.size(); ++b) {
      EXPECT_NEAR(p[b], q[b], 5 * e[b] + 1e-3) << key << " x = " << table.columns.at("x")[b];
    }
    EXPECT_LT(std::stod(table.attributes.at(std::string("hellinger_") + key)),
              3 * std::sqrt(bins / (8 * n)));
  }
  EXPECT_NEAR(std::stod(table.attributes.at("vc2_over_T")), 6.0,
              5 * std::stod(table.attributes.at("vc2_over_T_error")));
  EXPECT_NEAR(std::stod(table.attributes.at("u2_over_T")), 4.0,
              5 * std::stod(table.attributes.at("u2_over_T_error")));
}

}  // namespace
}  // namespace gran::analysis
