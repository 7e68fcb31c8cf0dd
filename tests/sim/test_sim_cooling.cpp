// Homogeneous cooling with constant restitution: Haff's law at early times.
//
// With e constant, the energy lost per collision is (1 - e^2) <u^2>_coll / 4 = (1 - e^2) T and
// the collision rate per particle is omega = omega0 sqrt(T) (Enskog, omega0 = 8 nu g(sigma) /
// sqrt(pi)), so dT/dt = -(1 - e^2) omega0 T^(3/2) / 2 and
//   T(t) = T0 / (1 + t / t0)^2,  i.e.  T^(-1/2) = T0^(-1/2) + s t,  s = (1 - e^2) omega0 / 4.

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "gran/sim/engine.hpp"
#include "gran/sim/initial_state.hpp"
#include "gran/sim/motion.hpp"

namespace gran::sim {
namespace {

double temperature_of(const Engine<Ballistic>& engine) {
  Eigen::Vector2d mean = Eigen::Vector2d::Zero();
  for (std::size_t i = 0; i < engine.size(); ++i) mean += engine.velocity_of(i);
  mean /= static_cast<double>(engine.size());
  double sum = 0.0;
  for (std::size_t i = 0; i < engine.size(); ++i) {
    sum += (engine.velocity_of(i) - mean).squaredNorm();
  }
  return sum / (2.0 * static_cast<double>(engine.size()));
}

TEST(HomogeneousCooling, FollowsHaffsLawAtEarlyTimes) {
  const std::size_t n = 4000;
  const double nu = 0.25, e = 0.9;
  const double box = std::sqrt(static_cast<double>(n) * std::numbers::pi / (4.0 * nu));
  Rng rng(99, RngStream::initial_state);
  InitialState lattice = make_lattice_state(n, box, 1.0, rng);
  NoForcing forcing;

  // Melt and equilibrate elastically (50 collisions per particle), then switch e on.
  EngineSetup melt;
  melt.box = box;
  melt.position = lattice.position;
  melt.velocity = lattice.velocity;
  Engine<Ballistic> elastic(melt, forcing);
  elastic.run_collisions(25 * static_cast<std::int64_t>(n));
  formats::Frame state;
  elastic.fill_frame(state);

  EngineSetup cooling;
  cooling.box = box;
  cooling.restitution = Restitution(RestitutionModel::constant, e, 0.75, 1.0);
  cooling.position = state.position;
  cooling.velocity = state.velocity;
  Engine<Ballistic> engine(cooling, forcing);
  const double t0_temperature = temperature_of(engine);

  // Early times: until T has fallen to about T0 / 2 (t ~ 3.4 t0^-1 ... before clustering).
  std::vector<double> t, y;
  const double dt = 0.25;
  for (int k = 1; k <= 20; ++k) {
    engine.run_until(dt);
    t.push_back(k * dt);
    y.push_back(1.0 / std::sqrt(temperature_of(engine)));
  }
  ASSERT_LT(temperature_of(engine), 0.75 * t0_temperature);  // it did cool

  // Least-squares line through (t, T^(-1/2)).
  double st = 0.0, sy = 0.0, stt = 0.0, sty = 0.0;
  const auto m = static_cast<double>(t.size());
  for (std::size_t k = 0; k < t.size(); ++k) {
    st += t[k];
    sy += y[k];
    stt += t[k] * t[k];
    sty += t[k] * y[k];
  }
  const double slope = (m * sty - st * sy) / (m * stt - st * st);
  const double intercept = (sy - slope * st) / m;

  // Prediction with Henderson's contact value g = (1 - 7 nu / 16) / (1 - nu)^2 (good to ~1 %
  // at nu = 0.25) and T0 from the switched-on state.
  const double g = (1.0 - 7.0 * nu / 16.0) / ((1.0 - nu) * (1.0 - nu));
  const double omega0 = 8.0 * nu * g / std::sqrt(std::numbers::pi);
  const double predicted = (1.0 - e * e) * omega0 / 4.0;
  std::printf("Haff slope %.5f, predicted %.5f; intercept %.5f vs T0^-1/2 %.5f\n", slope, predicted,
              intercept, 1.0 / std::sqrt(t0_temperature));
  // Tolerances: slope within 4 % (Henderson's g ~1 %, the non-Gaussian correction of the
  // cooling state ~1 % at e = 0.9, the statistics of 20 frames of 4000 disks ~1 %);
  // T^(-1/2) linear in t to 0.3 % at every frame; the line starts at T0^(-1/2) to 0.3 %.
  EXPECT_NEAR(slope / predicted, 1.0, 0.04);
  for (std::size_t k = 0; k < t.size(); ++k) {
    EXPECT_NEAR(y[k] / (intercept + slope * t[k]), 1.0, 0.003) << "t = " << t[k];
  }
  EXPECT_NEAR(intercept * std::sqrt(t0_temperature), 1.0, 0.003);
}

}  // namespace
}  // namespace gran::sim
