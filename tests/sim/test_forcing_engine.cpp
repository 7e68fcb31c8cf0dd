// The three heat baths driving the event-driven engine at nu = 0.5: energy bookkeeping, the
// steady states they reach, no overlaps under parabolic flights, determinism and resume.
// Sizes are chosen so the whole file runs in well under a minute in Release.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>
#include <utility>
#include <vector>

#include "gran/sim/accelerated_bath.hpp"
#include "gran/sim/accelerated_motion.hpp"
#include "gran/sim/boltzmann_bath.hpp"
#include "gran/sim/engine.hpp"
#include "gran/sim/initial_state.hpp"
#include "gran/sim/motion.hpp"
#include "gran/sim/steady_state.hpp"
#include "gran/sim/white_noise_bath.hpp"
#include "gran/sim/white_noise_calibration.hpp"

namespace {

using namespace gran::sim;

const Restitution paper{RestitutionModel::paper, 0.7, 0.75, 1.0};
const Restitution elastic{};

double box_for(std::size_t n, double nu) {
  return std::sqrt(static_cast<double>(n) * std::numbers::pi / 4.0 / nu);
}

EngineSetup lattice_setup(std::size_t n, double nu, double temperature, const Restitution& e,
                          std::uint64_t seed) {
  Rng rng(seed, RngStream::initial_state);
  InitialState initial = make_lattice_state(n, box_for(n, nu), temperature, rng);
  EngineSetup setup;
  setup.box = box_for(n, nu);
  setup.restitution = e;
  setup.position = std::move(initial.position);
  setup.velocity = std::move(initial.velocity);
  setup.forcing_rng = Rng(seed, RngStream::forcing).state();
  return setup;
}

template <class Motion>
double kinetic_energy(const Engine<Motion>& engine) {
  double sum = 0.0;
  for (std::size_t i = 0; i < engine.size(); ++i) sum += 0.5 * engine.velocity_of(i).squaredNorm();
  return sum;
}

/// The synchronised state as a resumed run would be given it.
template <class Motion>
EngineSetup checkpoint(const Engine<Motion>& engine, const EngineSetup& like) {
  EngineSetup setup;
  setup.box = engine.box();
  setup.restitution = like.restitution;
  for (std::size_t i = 0; i < engine.size(); ++i) {
    setup.position.push_back(engine.position(i));
    setup.velocity.push_back(engine.velocity_of(i));
    setup.image.push_back(engine.image(i));
    if (Motion::accelerated) setup.acceleration.push_back(engine.acceleration_of(i));
  }
  setup.forcing_rng = engine.forcing_rng().state();
  return setup;
}

template <class Motion>
void expect_same_state(const Engine<Motion>& a, const Engine<Motion>& b) {
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    ASSERT_EQ(a.position(i), b.position(i)) << "particle " << i;
    ASSERT_EQ(a.velocity_of(i), b.velocity_of(i)) << "particle " << i;
    ASSERT_EQ(a.acceleration_of(i), b.acceleration_of(i)) << "particle " << i;
    ASSERT_EQ(a.image(i), b.image(i)) << "particle " << i;
  }
  EXPECT_EQ(a.forcing_rng().state(), b.forcing_rng().state());
}

/// Temperature of one interval: time-averaged thermal energy per particle (V_cm subtracted).
double interval_temperature(const IntervalTally& tally, std::size_t n) {
  return tally.thermal_energy_integral / tally.duration / static_cast<double>(n);
}

// ---------------------------------------------------------------------------------------------
// White noise

TEST(WhiteNoiseEngine, EnergyBookkeepingIsExactAndBalancesInSteadyState) {
  // N = 500 at nu = 0.5 with the paper's e(u) and dv = 1 (steady T ~ 2). After 100 collisions
  // per particle, 40 intervals of 10 collisions per particle:
  //  - kinetic energy change = injected - dissipated, to rounding (1e-9 of the energy flow);
  //  - injected per kick = dv^2/2 within 5 standard errors (block error over the intervals);
  //  - in steady state injected = dissipated within 2 % (the difference is a fluctuation of
  //    the kinetic energy, ~ sqrt(N) T, against a flow of ~ 1e5).
  const std::size_t n = 500;
  const double dv = 1.0;
  WhiteNoiseBath bath(dv);
  Engine<Ballistic> engine(lattice_setup(n, 0.5, 2.0, paper, 41), bath);
  engine.start_forcing();
  engine.run_collisions(100 * 500 / 2);
  const double e0 = kinetic_energy(engine);
  double injected = 0.0;
  double dissipated = 0.0;
  std::vector<double> per_kick;
  for (int f = 0; f < 40; ++f) {
    engine.reset_tally();
    engine.run_collisions(10 * 500 / 2);
    const IntervalTally& t = engine.tally();
    injected += t.energy_injected;
    dissipated += t.energy_dissipated;
    per_kick.push_back(t.energy_injected / (2.0 * static_cast<double>(t.collisions)));
  }
  const double e1 = kinetic_energy(engine);
  EXPECT_NEAR(e1 - e0, injected - dissipated, 1e-9 * injected);
  const BlockMean kick = block_mean(per_kick, 10);
  EXPECT_NEAR(kick.mean, 0.5 * dv * dv, 5.0 * kick.error);
  EXPECT_LT(kick.error, 0.01);
  EXPECT_NEAR(injected / dissipated, 1.0, 0.02);
}

class WhiteNoiseTarget : public ::testing::TestWithParam<double> {};

TEST_P(WhiteNoiseTarget, CalibratedKickReachesTheTargetTemperature) {
  // nu = 0.5, paper restitution, N = 400. Calibration to 3 % (the stated tolerance), then an
  // independent production run with the chosen dv (another seed): its steady T must be within
  // 3 % of the target plus 3 standard errors of the run (velocity correlations make the
  // steady T differ from mean field by more than that, so the calibration is doing work).
  const double target = GetParam();
  WhiteNoiseCalibrationConfig config;
  config.particles = 400;
  config.box = box_for(400, 0.5);
  config.restitution = paper;
  config.seed = 7;
  config.target_temperature = target;
  const KickCalibration calibration = calibrate_white_noise_kick(config);
  ASSERT_TRUE(calibration.converged) << "after " << calibration.runs.size() << " runs";
  EXPECT_NEAR(calibration.temperature, target, 0.03 * target);

  config.seed = 8;
  const CalibrationRun check = white_noise_steady_temperature(config, calibration.kick, 0);
  EXPECT_NEAR(check.temperature, target, 0.03 * target + 3.0 * check.error);
  RecordProperty("kick", std::to_string(calibration.kick));
  RecordProperty("runs", static_cast<int>(calibration.runs.size()));
}

INSTANTIATE_TEST_SUITE_P(PaperTemperatures, WhiteNoiseTarget, ::testing::Values(30.0, 1.05));

TEST(WhiteNoiseEngine, RemoveDriftKeepsTotalMomentum) {
  WhiteNoiseBath bath(1.0, true);
  Engine<Ballistic> engine(lattice_setup(300, 0.5, 2.0, paper, 43), bath);
  engine.start_forcing();
  engine.run_collisions(30000);
  Eigen::Vector2d p = Eigen::Vector2d::Zero();
  for (std::size_t i = 0; i < engine.size(); ++i) p += engine.velocity_of(i);
  // Lattice start has zero momentum; 60000 opposite kicks and 30000 collisions: rounding.
  EXPECT_LT(p.norm(), 1e-9);
}

// ---------------------------------------------------------------------------------------------
// Boltzmann

TEST(BoltzmannEngine, ElasticGasRelaxesToTheBathTemperatureWithMaxwellianVelocities) {
  // Elastic disks (N = 400, nu = 0.5) start at T0 = 4 with a bath at T_b = 1 (K = 1). Each
  // particle is redrawn about once per 2 collisions per particle; after 100 collisions per
  // particle the initial excess has decayed by ~ exp(-50). Then 30 frames 20 collisions per
  // particle apart (nearly independent velocity samples):
  //  - T (time-averaged, V_cm subtracted) = T_b within 5 block errors, and within 2 %;
  //  - the 24000 velocity components pass a Kolmogorov-Smirnov test against N(0, T_b) at the
  //    0.1 % level (D < 1.95 / sqrt(n)); the frames are not strictly independent, which would
  //    only make the test stricter than nominal, and it passes.
  const std::size_t n = 400;
  BoltzmannBath bath(1, 1.0);
  Engine<Ballistic> engine(lattice_setup(n, 0.5, 4.0, elastic, 44), bath);
  engine.start_forcing();
  engine.run_collisions(100 * 400 / 2);
  std::vector<double> temperatures;
  std::vector<double> components;
  for (int f = 0; f < 30; ++f) {
    engine.reset_tally();
    engine.run_collisions(20 * 400 / 2);
    temperatures.push_back(interval_temperature(engine.tally(), n));
    for (std::size_t i = 0; i < n; ++i) {
      components.push_back(engine.velocity_of(i).x());
      components.push_back(engine.velocity_of(i).y());
    }
  }
  const BlockMean t = block_mean(temperatures, 10);
  EXPECT_NEAR(t.mean, 1.0, 5.0 * t.error);
  EXPECT_NEAR(t.mean, 1.0, 0.02);
  std::sort(components.begin(), components.end());
  const auto count = static_cast<double>(components.size());
  double distance = 0.0;
  for (std::size_t k = 0; k < components.size(); ++k) {
    const double cdf = 0.5 * std::erfc(-components[k] / std::sqrt(2.0));
    distance = std::max({distance, std::abs(cdf - static_cast<double>(k) / count),
                         std::abs(cdf - static_cast<double>(k + 1) / count)});
  }
  EXPECT_LT(distance, 1.95 / std::sqrt(count));
}

// ---------------------------------------------------------------------------------------------
// Accelerated

TEST(AcceleratedEngine, NoOverlapsAndExactWorkBookkeepingOverALongRun) {
  // N = 400 at nu = 0.5, paper restitution, a = 1. 400 synchronisations (each checks every
  // pair for overlap beyond 1e-9 sigma) over 1e6 collisions (2500 per particle). The kinetic
  // energy change must equal the work of the accelerations minus the collisional loss to
  // rounding (1e-9 of the energy flow); the gas must reach a steady T (the work balances the
  // loss within 2 % over the recorded part).
  const std::size_t n = 400;
  AcceleratedBath bath(1.0);
  EngineSetup setup = lattice_setup(n, 0.5, 1.0, paper, 45);
  setup.check_overlaps = true;
  Engine<Accelerated> engine(std::move(setup), bath);
  engine.start_forcing();
  engine.run_collisions(100 * 400 / 2);
  const double e0 = kinetic_energy(engine);
  double injected = 0.0;
  double dissipated = 0.0;
  SteadyStateDetector detector;
  for (int f = 0; f < 400; ++f) {
    engine.reset_tally();
    engine.run_collisions(2500);
    injected += engine.tally().energy_injected;
    dissipated += engine.tally().energy_dissipated;
    detector.accumulate(interval_temperature(engine.tally(), n));
  }
  EXPECT_NO_THROW(engine.check_overlaps());
  EXPECT_NEAR(kinetic_energy(engine) - e0, injected - dissipated, 1e-9 * injected);
  EXPECT_NEAR(injected / dissipated, 1.0, 0.02);
  const SteadyState steady = detector.result();
  EXPECT_TRUE(steady.steady);
  RecordProperty("steady_temperature", std::to_string(steady.mean));
  for (std::size_t i = 0; i < n; ++i) EXPECT_NEAR(engine.acceleration_of(i).norm(), 1.0, 1e-15);
}

// ---------------------------------------------------------------------------------------------
// Determinism and resume, every bath

template <class Motion>
void expect_deterministic_and_resumable(Forcing& bath_a, Forcing& bath_b, Forcing& bath_c,
                                        const Restitution& e) {
  // Run A: 4 intervals of 0.5 time units. Run B: same seed, same schedule (determinism).
  // Run C: 2 intervals, then a new engine from the checkpointed state (positions, velocities,
  // images, accelerations, forcing RNG - no start_forcing), 2 more intervals: bit-identical.
  const EngineSetup setup = lattice_setup(300, 0.5, 2.0, e, 46);
  Engine<Motion> a(setup, bath_a);
  Engine<Motion> b(setup, bath_b);
  Engine<Motion> c(setup, bath_c);
  a.start_forcing();
  b.start_forcing();
  c.start_forcing();
  for (int f = 0; f < 4; ++f) {
    a.run_until(0.5);
    b.run_until(0.5);
  }
  expect_same_state(a, b);
  c.run_until(0.5);
  c.run_until(0.5);
  Engine<Motion> resumed(checkpoint(c, setup), bath_c);
  resumed.run_until(0.5);
  resumed.run_until(0.5);
  expect_same_state(a, resumed);
  EXPECT_GT(a.statistics().collisions, 1000);
}

/// Runs one setup with the look-ahead on and off (baths a and b: two copies of one bath) for
/// three slices of n collisions and expects bit-identical states, no overlaps at any
/// synchronisation and the same event counts.
template <class Motion>
void expect_look_ahead_changes_nothing(EngineSetup setup, Forcing& bath_on, Forcing& bath_off) {
  setup.check_overlaps = true;
  EngineSetup off = setup;
  setup.look_ahead = LookAhead::on;
  off.look_ahead = LookAhead::off;
  const auto n = static_cast<std::int64_t>(setup.position.size());
  Engine<Motion> a(std::move(setup), bath_on);
  Engine<Motion> b(std::move(off), bath_off);
  a.start_forcing();
  b.start_forcing();
  for (int f = 0; f < 3; ++f) {
    a.run_collisions(n);
    b.run_collisions(n);
  }
  expect_same_state(a, b);
  EXPECT_EQ(a.statistics().cell_crossings, b.statistics().cell_crossings);
  EXPECT_EQ(a.statistics().stale_events, b.statistics().stale_events);
}

TEST(LookAhead, ChangesTheSpeedOnlyNeverTheTrajectory) {
  // The look-ahead only prefetches: with it on and off, undriven and driven runs reach
  // bit-identical states. N = 17000 is above the threshold, where it is on by default; N = 300
  // has a calendar of three levels. White noise and the Boltzmann bath run the bath's
  // forecast (Forcing::next_touched); the accelerated bath has none, but its own records.
  for (const std::size_t n : {std::size_t{300}, std::size_t{17000}}) {
    SCOPED_TRACE("N = " + std::to_string(n));
    {
      NoForcing on, off;
      expect_look_ahead_changes_nothing<Ballistic>(lattice_setup(n, 0.5, 2.0, paper, 47), on, off);
    }
    {
      WhiteNoiseBath on(1.0), off(1.0);
      expect_look_ahead_changes_nothing<Ballistic>(lattice_setup(n, 0.5, 2.0, paper, 47), on, off);
    }
    {
      BoltzmannBath on(2, 1.5), off(2, 1.5);
      expect_look_ahead_changes_nothing<Ballistic>(lattice_setup(n, 0.5, 1.5, paper, 48), on, off);
    }
    {
      AcceleratedBath on(1.0), off(1.0);
      expect_look_ahead_changes_nothing<Accelerated>(lattice_setup(n, 0.5, 1.0, paper, 49), on,
                                                     off);
    }
  }
}

TEST(ForcingDeterminism, WhiteNoise) {
  WhiteNoiseBath a(1.0), b(1.0), c(1.0);
  expect_deterministic_and_resumable<Ballistic>(a, b, c, paper);
}

TEST(ForcingDeterminism, Boltzmann) {
  BoltzmannBath a(2, 1.5), b(2, 1.5), c(2, 1.5);
  expect_deterministic_and_resumable<Ballistic>(a, b, c, paper);
}

TEST(ForcingDeterminism, Accelerated) {
  AcceleratedBath a(1.0), b(1.0), c(1.0);
  expect_deterministic_and_resumable<Accelerated>(a, b, c, paper);
}

}  // namespace
