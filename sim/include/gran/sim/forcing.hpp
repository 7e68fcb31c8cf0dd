#pragma once
// The extension point for heat baths: what the engine calls, and what a bath may do.
//
// Call sequence (engine side, all times in sigma/v0 on the engine's local clock, which is
// re-based to 0 at every output frame):
//   1. Fresh run only: after the initial state is built and before equilibration, the engine
//      calls start(ctx) once (e.g. to give every particle its first acceleration). A resumed
//      run does NOT call start(): accelerations and the forcing RNG come from the checkpoint,
//      and the bath's own extra state from restore_state().
//   2. After every binary collision (i, j), once the collision rule has set the new velocities
//      of i and j and the collision has been booked in the interval observables, the engine
//      calls after_collision(ctx, i, j). ctx.now() is the collision time.
//   3. When after_collision returns, the engine re-predicts i, j and every particle whose
//      velocity or acceleration the bath changed (each once), then continues.
//
// Rules for a bath:
//   - Change particles only through ForcingContext; never keep the context beyond the call.
//   - Particle numbers (i, j and the i of ForcingContext) are the engine's internal numbering:
//     0 ... N-1 in cell order, renewed at every synchronisation (output frame), not the ids of
//     the output file. Use them within a call, never keep them: a bath picks particles by
//     their number uniformly at random, or takes the numbers it is given, which are the same
//     particles in any numbering. (The engine saves a memory access per kick that way.)
//   - Draw random numbers only from ctx.rng() (the run's RngStream::forcing stream, whose state
//     the engine checkpoints every frame), so runs are reproducible and resumable bit for bit.
//   - Book every energy change you cause with ctx.add_injected_energy() (it goes to the
//     interval_energy_injected observable). Book the exact change of kinetic energy
//     m (|v'|^2 - |v|^2) / 2 with m = 1, not its mean. The work done by constant accelerations
//     during free flight is booked by the engine itself (it knows the flight times); a bath
//     only books the velocity jumps it makes.
//   - Any state beyond the RNG and the accelerations (rarely needed) goes through
//     state_words() / save_state() / restore_state(), stored in the frame checkpoint.
//   - A bath that changes particles other than the colliders says which through
//     next_touched(), computed by the same drawing function as after_collision's draws.

#include <Eigen/Core>
#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "gran/formats/parameters.hpp"
#include "gran/sim/random.hpp"

namespace gran::sim {

/// What the engine lets a bath see and change. Implemented by the engine; valid only during a
/// call of Forcing::start or Forcing::after_collision.
class ForcingContext {
 public:
  virtual ~ForcingContext() = default;

  [[nodiscard]] virtual std::size_t particle_count() const = 0;
  /// Current time on the engine's local clock, sigma/v0.
  [[nodiscard]] virtual double now() const = 0;

  /// Velocity of particle i at now(), v0. (Brings i to now() first; cheap.)
  [[nodiscard]] virtual Eigen::Vector2d velocity(std::size_t i) = 0;
  /// Sets the velocity of particle i at now(), v0; the engine re-predicts i afterwards.
  /// Does not book energy (see add_injected_energy).
  virtual void set_velocity(std::size_t i, const Eigen::Vector2d& v) = 0;

  /// Constant acceleration of particle i, v0^2/sigma (zero under ballistic motion).
  [[nodiscard]] virtual Eigen::Vector2d acceleration(std::size_t i) const = 0;
  /// Sets the constant acceleration of particle i from now() on; the engine re-predicts i.
  /// Only allowed when the bath's uses_acceleration() is true (the engine then runs the
  /// Accelerated motion policy); otherwise throws SimulationError.
  virtual void set_acceleration(std::size_t i, const Eigen::Vector2d& a) = 0;

  /// The bath's own random stream (RngStream::forcing).
  virtual Rng& rng() = 0;

  /// Adds energy put into the system to the current interval's injected energy, m v0^2.
  virtual void add_injected_energy(double energy) = 0;
};

/// A heat bath. `NoForcing` below is the `--forcing none` implementation.
class Forcing {
 public:
  virtual ~Forcing() = default;

  /// The --forcing value: "none", "white-noise", "accelerated", "boltzmann".
  [[nodiscard]] virtual std::string name() const = 0;

  /// True if particles carry constant accelerations (selects the Accelerated motion policy,
  /// parabolic flights). Must not change during a run.
  [[nodiscard]] virtual bool uses_acceleration() const { return false; }

  /// Everything to store under /parameters (keys from formats/parameter_keys.hpp, e.g.
  /// forcing/kick); the engine adds forcing/model = name() itself.
  [[nodiscard]] virtual formats::Parameters parameters() const { return {}; }

  /// Once, at the start of a fresh run (see the call sequence above).
  virtual void start(ForcingContext& ctx) = 0;

  /// After every collision of particles i and j (i != j).
  virtual void after_collision(ForcingContext& ctx, std::size_t i, std::size_t j) = 0;

  /// Whom the next after_collision() will change besides the colliders, for the engine's
  /// look-ahead (particle_forecast.hpp): makes on `rng` exactly the draws after_collision
  /// makes when the forcing stream is in rng's state and no drawn particle has to be avoided
  /// as a collider, and puts the particles it would change in `touched` (cleared first), of
  /// n = ctx.particle_count(). A bath implements both with one drawing function, so that they
  /// cannot drift apart. The engine calls it on copies of the stream only: it cannot change a
  /// trajectory. Returns false, drawing nothing, if the bath changes no particle but the
  /// colliders (the default); the answer must not change during a run.
  [[nodiscard]] virtual bool next_touched(Rng& rng, std::size_t n,
                                          std::vector<std::size_t>& touched) const {
    (void)rng;
    (void)n;
    (void)touched;
    return false;
  }

  /// Extra checkpoint words this bath needs (0 for memoryless baths). Constant during a run.
  [[nodiscard]] virtual std::size_t state_words() const { return 0; }
  virtual void save_state(std::span<std::uint64_t> words) const { (void)words; }
  virtual void restore_state(std::span<const std::uint64_t> words) { (void)words; }
};

/// `--forcing none`: undriven (elastic equilibrium or homogeneous cooling). Does nothing.
class NoForcing final : public Forcing {
 public:
  [[nodiscard]] std::string name() const override { return "none"; }
  void start(ForcingContext& /*ctx*/) override {}
  void after_collision(ForcingContext& /*ctx*/, std::size_t /*i*/, std::size_t /*j*/) override {}
};

}  // namespace gran::sim
