// End to end on a real gran-sim run: elastic hard disks at nu = 0.5 in equilibrium. The
// trajectory is made by the ctest fixture structure_elastic_run (tests/analysis/CMakeLists.txt);
// its path comes in GRAN_STRUCTURE_ELASTIC_RUN.
//
// Physics: in equilibrium the velocities are Maxwellian and independent of the positions and
// of each other, apart from the fixed total momentum; so S_par(k) = S_perp(k) =
// T (1 - S(k) / N) with S(k) the density structure factor, O(1): T within 1e-2 at every k
// for N = 400, far below the errors here. A driven granular gas, whose S_perp rises well above
// T at small k, fails the check.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>

#include "gran/analysis/block_average.hpp"
#include "gran/analysis/structure_factor.hpp"
#include "gran/formats/trajectory_reader.hpp"

namespace gran::analysis {
namespace {

// Each bin's deviation over its block error is t-distributed with blocks - 1 = 9 degrees of
// freedom when the blocks are independent: P(|t| > 3) = 1.5 %, P(|t| > 7) = 6e-5 (under
// 0.4 % for the ~56 values together). Blocks are 20 sigma/v0 long, longer than the decay of
// the slowest (transverse, k = 2 pi / L) mode. Tests: no value beyond 7 errors, at most 10 %
// beyond 3; the average over all wave vectors of S/T within 7 of its block errors of 1.
TEST(StructureElasticEndToEnd, StructureFactorsEqualTemperature) {
  const formats::TrajectoryReader reader(GRAN_STRUCTURE_ELASTIC_RUN);
  StructureFactorConfig params;
  params.dk = default_dk(reader.info().first_box);
  StructureFactor sf(params);
  for (std::size_t f = 2; f < reader.frame_count(); ++f) sf.accumulate(reader.read_frame(f));
  const std::size_t blocks = 10;
  ASSERT_GE(sf.frames(), 10 * blocks);
  const StructureFactorResult r = sf.result(blocks);
  int checked = 0;
  int beyond3 = 0;
  double worst = 0.0;
  for (std::size_t b = 0; b < sf.bins(); ++b) {
    if (r.wave_vectors[b] == 0.0) continue;
    for (const auto& [name, me] :
         {std::pair{"par", r.s_par_over_T[b]}, std::pair{"perp", r.s_perp_over_T[b]}}) {
      ASSERT_TRUE(std::isfinite(me.error) && me.error > 0.0) << name << " bin " << b;
      const double z = std::abs(me.mean - 1.0) / me.error;
      worst = std::max(worst, z);
      ++checked;
      if (z > 3.0) ++beyond3;
      EXPECT_LT(z, 7.0) << name << " k = " << r.k[b] << ": S/T = " << me.mean << " +- " << me.error;
    }
  }
  // Pooled over every wave vector, frame by frame.
  std::vector<double> pooled;
  for (std::size_t f = 0; f < sf.frames(); ++f) {
    const StructureSums& s = sf.per_frame()[f];
    double sum = 0.0;
    double count = 0.0;
    for (std::size_t b = 0; b < s.bins(); ++b) {
      sum += s.par[b] + s.perp[b];
      count += 2.0 * s.wave_vectors[b];
    }
    pooled.push_back(sum / count / sf.temperatures()[f]);
  }
  const MeanError all = block_average(pooled, blocks);
  std::printf(
      "structure, elastic disks: %d bin values, %d beyond 3 errors, worst %.2f errors; "
      "all k: S/T = %.4f +- %.4f (method %s)\n",
      checked, beyond3, worst, all.mean, all.error, sf.method_used().c_str());
  EXPECT_GT(checked, 40);
  EXPECT_LE(beyond3, checked / 10);
  EXPECT_LT(std::abs(all.mean - 1.0), 7.0 * all.error);
}

}  // namespace
}  // namespace gran::analysis
