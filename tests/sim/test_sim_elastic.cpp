// Acceptance physics of the engine: elastic hard disks at nu = 0.5 (N = 1762, one run of about
// 5e6 collisions through the real run driver and H5MD writer, read back with the reader).
// Reference values and their sources: docs/physics.md, section 11.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>
#include <vector>

#include "gran/formats/observables.hpp"
#include "gran/formats/trajectory_reader.hpp"
#include "gran/sim/cell_grid.hpp"
#include "gran/sim/simulation.hpp"
#include "sim_test_support.hpp"

namespace gran::sim {
namespace {

namespace obs = formats::observables;

class ElasticDisks : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new test::TempDir("ElasticDisks");
    SimConfig c;
    c.particles = 1762;
    c.packing = 0.5;
    c.restitution = "elastic";
    c.frames = 201;  // 200 intervals of 4 sigma/v0: about 4.9e6 collisions
    c.frame_interval = 4.0;
    c.equilibrate = 100.0;
    c.seed = 20261212;
    c.collision_log = "20";
    c.output = *dir_ / "elastic.h5";
    summary_ = run_simulation(c);
    reader_ = new formats::TrajectoryReader(c.output);
  }
  static void TearDownTestSuite() {
    delete reader_;
    delete dir_;
  }
  static std::vector<double> series(const obs::Spec& spec) {
    std::vector<double> v = reader_->observable(std::string(spec.name));
    v.erase(v.begin());  // frame 0 closes no interval
    return v;
  }
  static inline test::TempDir* dir_ = nullptr;
  static inline formats::TrajectoryReader* reader_ = nullptr;
  static inline RunSummary summary_{};
  static constexpr double n_ = 1762.0;
};

TEST_F(ElasticDisks, EnergyIsConservedTo1e10) {
  ASSERT_GE(summary_.collisions, 1'000'000);
  const std::vector<double> kinetic = reader_->observable(std::string(obs::kinetic_energy.name));
  double worst = 0.0;
  for (const double k : kinetic) worst = std::max(worst, std::abs(k / kinetic.front() - 1.0));
  EXPECT_LT(worst, 1e-10) << "over " << summary_.collisions << " collisions";
  // Nothing is dissipated or injected in an elastic, undriven run.
  for (const double d : series(obs::interval_energy_dissipated)) ASSERT_EQ(d, 0.0);
  for (const double d : series(obs::interval_energy_injected)) ASSERT_EQ(d, 0.0);
}

TEST_F(ElasticDisks, VirialCompressibilityMatchesKolafaRottner) {
  // Z = P / (n T) = 1 + sum sigma |dp| / (2 A t n T), per frame, with T the time average of
  // the thermal energy over the interval; error bar from 20 blocks of 10 frames (each frame
  // holds ~25,000 collisions, so blocks are far longer than any correlation time).
  const double box = std::get<double>(*reader_->parameter("box"));
  const double area = box * box;
  const double density = n_ / area;
  const auto virial = series(obs::interval_sum_virial);
  const auto thermal = series(obs::interval_thermal_energy_integral);
  const auto duration = series(obs::interval_duration);
  std::vector<double> z;
  for (std::size_t k = 0; k < virial.size(); ++k) {
    const double temperature = thermal[k] / (n_ * duration[k]);
    z.push_back(1.0 + virial[k] / (2.0 * area * duration[k] * density * temperature));
  }
  const test::MeanError result = test::block_average(z, 20);
  const double reference = 4.10636;
  std::printf("Z = %.5f +- %.5f from %lld collisions (reference 4.10636)\n", result.mean,
              result.error, static_cast<long long>(summary_.collisions));
  // Within 3 standard errors of the reference (a 0.3 % false-alarm rate for a correct
  // engine), and within 0.3 % absolutely.
  EXPECT_LT(std::abs(result.mean - reference), 3.0 * result.error)
      << "Z = " << result.mean << " +- " << result.error;
  EXPECT_LT(std::abs(result.mean / reference - 1.0), 0.003);
  // The error bar is the size expected from ~5e6 collisions (relative ~1/sqrt(C)), so the
  // 3-sigma check above has teeth.
  EXPECT_LT(result.error, 0.003);
}

TEST_F(ElasticDisks, CollisionFrequencyIsEnskogWithinOnePercent) {
  // omega = 2 C / (N t) against 7.010 sqrt(T) (Enskog with the Kolafa-Rottner g(sigma)).
  const auto collisions = series(obs::interval_collisions);
  const auto thermal = series(obs::interval_thermal_energy_integral);
  const auto duration = series(obs::interval_duration);
  double c = 0.0, e = 0.0, t = 0.0;
  for (std::size_t k = 0; k < collisions.size(); ++k) {
    c += collisions[k];
    e += thermal[k];
    t += duration[k];
  }
  const double temperature = e / (n_ * t);
  const double omega = 2.0 * c / (n_ * t);
  std::printf("omega / sqrt(T) = %.4f (Enskog 7.010)\n", omega / std::sqrt(temperature));
  EXPECT_NEAR(omega / (7.010 * std::sqrt(temperature)), 1.0, 0.01);
}

TEST_F(ElasticDisks, VelocityComponentsAreMaxwellian) {
  // Kolmogorov-Smirnov on v_x and v_y / sqrt(T) from 20 frames 40 sigma/v0 apart (each
  // particle suffers ~280 collisions between them, so the samples are independent): 35,240
  // samples per component against the standard normal CDF, rejected above sqrt(n) D = 1.949
  // (0.1 % level). The same samples against a Laplace law of equal variance must be rejected,
  // which shows the test has the power to see a non-Maxwellian distribution.
  std::vector<double> vx, vy;
  const auto temperature = reader_->observable(std::string(obs::temperature.name));
  for (std::size_t f = 10; f < reader_->frame_count(); f += 10) {
    const formats::Frame frame = reader_->read_frame(f);
    const double scale = 1.0 / std::sqrt(temperature[f]);
    for (const auto& v : frame.velocity) {
      vx.push_back(v.x() * scale);
      vy.push_back(v.y() * scale);
    }
  }
  const auto normal = [](double x) { return 0.5 * std::erfc(-x / std::numbers::sqrt2); };
  EXPECT_LT(test::ks_statistic(vx, normal), test::ks_critical_0_1_percent);
  EXPECT_LT(test::ks_statistic(vy, normal), test::ks_critical_0_1_percent);
  const auto laplace = [](double x) {
    const double b = 1.0 / std::numbers::sqrt2;  // variance 2 b^2 = 1
    return x < 0.0 ? 0.5 * std::exp(x / b) : 1.0 - 0.5 * std::exp(-x / b);
  };
  EXPECT_GT(test::ks_statistic(vx, laplace), test::ks_critical_0_1_percent);
}

TEST_F(ElasticDisks, CollisionSpeedsFollowPvc) {
  // P(v_c) = v_c^2 exp(-v_c^2 / 4T) / (2 sqrt(pi) T^(3/2)), whose CDF is
  // erf(s) - (2 / sqrt(pi)) s exp(-s^2), s = v_c / (2 sqrt T). Every 20th collision is logged
  // (~2.4e5 records); KS at the 0.1 % level as above; the mean against 4 sqrt(T / pi) to
  // 0.5 % (its standard error is ~0.1 %).
  ASSERT_TRUE(reader_->has_collision_log());
  const auto records = reader_->read_collisions();
  ASSERT_GT(records.size(), 100'000U);
  const auto thermal = series(obs::interval_thermal_energy_integral);
  const auto duration = series(obs::interval_duration);
  double e = 0.0, t = 0.0;
  for (std::size_t k = 0; k < thermal.size(); ++k) {
    e += thermal[k];
    t += duration[k];
  }
  const double temperature = e / (n_ * t);
  std::vector<double> speeds;
  double sum = 0.0;
  for (const auto& r : records) {
    speeds.push_back(r.relative_speed);
    sum += r.relative_speed;
    ASSERT_GT(r.approach_speed, 0.0);
    ASSERT_LE(r.approach_speed, r.relative_speed * (1.0 + 1e-12));
    ASSERT_EQ(r.restitution, 1.0);
  }
  const auto cdf = [temperature](double v) {
    const double s = v / (2.0 * std::sqrt(temperature));
    return std::erf(s) - 2.0 / std::sqrt(std::numbers::pi) * s * std::exp(-s * s);
  };
  EXPECT_LT(test::ks_statistic(speeds, cdf), test::ks_critical_0_1_percent);
  const double mean = sum / static_cast<double>(speeds.size());
  EXPECT_NEAR(mean / (4.0 * std::sqrt(temperature / std::numbers::pi)), 1.0, 0.005);
}

TEST(DiluteElasticDisks, VirialMatchesTheVirialSeriesWithLargeCells) {
  // nu = 0.05, N = 1000: the cells are wider than sqrt(2) sigma, so the engine takes its
  // general neighbour scan (the nu = 0.5 tests above run the batched one). Reference: the
  // virial series of hard disks, Z = 1 + 2 nu + 3.1280 nu^2 + 4.2579 nu^3 + 5.3369 nu^4
  // + 6.3626 nu^5 = 1.108387 (the next terms add < 1e-6). About 1.2e6 collisions; error bar
  // from 20 blocks of 10 frames (each frame ~6000 collisions).
  const std::size_t n = 1000;
  const double nu = 0.05;
  const double box = std::sqrt(static_cast<double>(n) * std::numbers::pi / (4.0 * nu));
  ASSERT_GT(CellGrid(box, n, 1.0).capacity(), 4) << "the test must exercise the general scan";
  test::TempDir dir("DiluteElasticDisks");
  SimConfig c;
  c.particles = static_cast<std::int64_t>(n);
  c.packing = nu;
  c.restitution = "elastic";
  c.frames = 201;
  c.frame_interval = 50.0;
  c.equilibrate = 20.0;
  c.seed = 5;
  c.output = dir / "dilute.h5";
  const RunSummary summary = run_simulation(c);
  ASSERT_GE(summary.collisions, 1'000'000);
  formats::TrajectoryReader reader(c.output);
  const auto values = [&](const obs::Spec& spec) {
    std::vector<double> v = reader.observable(std::string(spec.name));
    v.erase(v.begin());
    return v;
  };
  const auto virial = values(obs::interval_sum_virial);
  const auto thermal = values(obs::interval_thermal_energy_integral);
  const auto duration = values(obs::interval_duration);
  std::vector<double> z;
  for (std::size_t k = 0; k < virial.size(); ++k) {
    const double temperature = thermal[k] / (static_cast<double>(n) * duration[k]);
    z.push_back(1.0 + virial[k] / (2.0 * duration[k] * static_cast<double>(n) * temperature));
  }
  const test::MeanError result = test::block_average(z, 20);
  const double reference = 1.108387;
  std::printf("dilute Z = %.5f +- %.5f (virial series 1.108387)\n", result.mean, result.error);
  // Within 3 standard errors (0.3 % false alarms) and 0.3 %; the error bar is small enough
  // (measured 1.1e-4, 0.1 % of Z - 1) for the check to see a wrong contact time or a lost pair.
  EXPECT_LT(std::abs(result.mean - reference), 3.0 * result.error)
      << "Z = " << result.mean << " +- " << result.error;
  EXPECT_LT(std::abs(result.mean / reference - 1.0), 0.003);
  EXPECT_LT(result.error, 0.001);
}

}  // namespace
}  // namespace gran::sim
