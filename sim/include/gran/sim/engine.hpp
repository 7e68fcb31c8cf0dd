#pragma once
// The event-driven engine for inelastic hard disks (diameter sigma = 1, mass m = 1) in a
// periodic square box.
//
// Design (see also docs/architecture.md):
//  - Hot data: one compact record per particle (Motion::Particle: position, velocity, local
//    clock, change counter, cell; then its event) - particles are brought to the current time
//    lazily, only when an event involves them.
//  - One scheduled event per particle: its earliest predicted collision (partner + the
//    partner's change counter at prediction, which invalidates it if the partner changed) or
//    its next cell-wall crossing, whichever comes first; the times are kept in an 8-ary
//    min-tree (EventCalendar).
//  - Cell crossings keep the cell lists exact; with straight flights only the three newly
//    adjacent cells are scanned after a crossing (the stored candidate stays a valid bound).
//  - Internally particles are numbered in cell order (re-sorted at every synchronisation) for
//    memory locality; every public function sees the particle ids, the Forcing the internal
//    numbers (forcing.hpp).
//  - At every synchronisation (output frame, end of equilibration) all particles are brought to
//    the same time, positions are wrapped into [0, L) (image counters updated), the clock is
//    re-based to 0, the cell lists are rebuilt in index order and every event is predicted
//    afresh. The state after a synchronisation is therefore a pure function of (positions,
//    velocities, accelerations, RNG), which makes --resume bit-for-bit by construction.
//
// Times are sigma/v0 on the local clock (0 at the last synchronisation).

#include <Eigen/Core>
#include <cstdint>
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "gran/formats/frame.hpp"
#include "gran/sim/cell_grid.hpp"
#include "gran/sim/error.hpp"
#include "gran/sim/event_calendar.hpp"
#include "gran/sim/event_look_ahead.hpp"
#include "gran/sim/forcing.hpp"
#include "gran/sim/motion.hpp"
#include "gran/sim/random.hpp"
#include "gran/sim/restitution.hpp"

namespace gran::sim {

/// Sums over the collisions and the time of one interval between synchronisations; the
/// per-interval observables of formats/observables.hpp.
struct IntervalTally {
  double duration = 0.0;                    ///< sigma/v0
  std::int64_t collisions = 0;              ///< 1
  double sum_approach_speed = 0.0;          ///< sum u, v0
  double sum_restitution_speed = 0.0;       ///< sum e u, v0
  double sum_virial = 0.0;                  ///< sum sigma |dp|, m v0 sigma
  double sum_relative_speed_squared = 0.0;  ///< sum |v1 - v2|^2, v0^2
  double thermal_energy_integral = 0.0;     ///< int sum m |v - V_cm|^2 / 2 dt, m v0^2 sigma/v0
  double energy_dissipated = 0.0;           ///< sum m (1 - e^2) u^2 / 4, m v0^2
  double energy_injected = 0.0;             ///< forcing + work of accelerations, m v0^2
};

/// Event counts since construction (for benchmarks and diagnostics).
struct EngineStatistics {
  std::int64_t collisions = 0;
  std::int64_t cell_crossings = 0;
  std::int64_t stale_events = 0;  ///< predicted collisions invalidated by a partner's change
  std::int64_t synchronisations = 0;
};

/// Whether the engine prefetches the data of the coming events and of the particles the bath
/// will change (EventLookAhead). It changes speed only, never the trajectory.
enum class LookAhead {
  automatic,  ///< on when the particle records outgrow a 1 MB L2 cache (N > 16384)
  on,
  off,
};

/// The initial or restored state of a run.
struct EngineSetup {
  double box = 0.0;  ///< L, sigma
  Restitution restitution;
  std::vector<Eigen::Vector2d> position;      ///< sigma, in [0, L)
  std::vector<Eigen::Vector2d> velocity;      ///< v0
  std::vector<Eigen::Vector2i> image;         ///< empty = all zero
  std::vector<Eigen::Vector2d> acceleration;  ///< v0^2/sigma; empty = zero (required empty
                                              ///< for Ballistic)
  Rng::State forcing_rng{};                   ///< the RngStream::forcing state
  std::int64_t collision_log_every = 0;       ///< log every k-th collision; 0 = none
  std::int64_t collision_log_phase = 0;       ///< collisions counted before (for resume)
  bool check_overlaps = false;                ///< check every pair at each synchronisation
  LookAhead look_ahead = LookAhead::automatic;
};

template <MotionPolicy Motion>
class Engine final : private ForcingContext {
 public:
  /// Throws SimulationError for inconsistent input or overlapping disks (always checked here).
  Engine(EngineSetup setup, Forcing& forcing);
  /// The look-ahead holds references to the engine's own members.
  Engine(const Engine&) = delete;
  Engine& operator=(const Engine&) = delete;

  /// Calls forcing.start() (fresh runs only) and re-predicts everything.
  void start_forcing();

  /// Runs every event up to local time t >= 0, then synchronises at t (the clock restarts at
  /// 0 with the state at t).
  void run_until(double t);
  /// Runs until `count` more collisions have happened, then synchronises at the time of the
  /// last one. Returns the time advanced, sigma/v0.
  double run_collisions(std::int64_t count);

  /// The tally since the last reset (each synchronisation closes the interval's duration).
  [[nodiscard]] const IntervalTally& tally() const { return tally_; }
  void reset_tally() { tally_ = IntervalTally{}; }
  /// Switches the look-ahead (EngineSetup::look_ahead) from the next event on, for benchmarks
  /// that compare it on and off in alternating slices of one run. Speed only.
  void set_look_ahead(LookAhead mode);
  [[nodiscard]] const EngineStatistics& statistics() const { return stats_; }

  /// The synchronised state (valid right after construction, run_until, run_collisions).
  [[nodiscard]] std::size_t size() const { return hot_.size(); }
  [[nodiscard]] double box() const { return grid_.box(); }
  [[nodiscard]] Eigen::Vector2d position(std::size_t i) const;
  [[nodiscard]] Eigen::Vector2d velocity_of(std::size_t i) const;
  [[nodiscard]] Eigen::Vector2d acceleration_of(std::size_t i) const;
  [[nodiscard]] Eigen::Vector2i image(std::size_t i) const { return image_[internal(i)]; }
  /// Fills frame.position/velocity/image/box (step and time are the caller's).
  void fill_frame(formats::Frame& frame) const;

  /// Starts the recorded part of a fresh run: image counters restart at zero, collisions are
  /// logged every `log_every`-th (0 = none) counting from here.
  void start_recording(std::int64_t log_every) {
    for (auto& image : image_) image.setZero();
    log_every_ = log_every;
    log_phase_ = 0;
    log_.clear();
  }

  [[nodiscard]] const Rng& forcing_rng() const { return rng_; }
  [[nodiscard]] std::int64_t collision_log_phase() const { return log_phase_; }
  /// Logged collisions since the last call (times on the local clock of their interval).
  std::vector<formats::CollisionRecord> take_collision_log();

  /// Throws SimulationError naming both particles if two disks overlap by more than 1e-9
  /// sigma (relative) in the synchronised state.
  void check_overlaps() const;

  /// Called about every 2^18 events with (collisions so far in this run call, local time).
  void set_progress(std::function<void(std::int64_t, double)> progress) {
    progress_ = std::move(progress);
  }

  /// Heap memory of the engine (state, events, calendar, cells), bytes.
  [[nodiscard]] std::size_t memory_bytes() const;

 private:
  using Particle = typename Motion::Particle;
  /// A particle and its one scheduled event. The calendar holds the event's time, the
  /// earlier of the candidate collision and the next cell crossing (whose wall is in
  /// Particle::cell), so a calendar time other than t_collision is a crossing. For straight
  /// flights the record is one 64-byte cache line: popping an event reads its particle and
  /// event together, and a prediction writes the line it has just read.
  struct alignas(sizeof(Particle) == 48 ? 64 : alignof(Particle)) Record : Particle {
    double t_collision;  ///< local time of the candidate collision (+inf if none)
    std::int32_t partner;
    std::uint32_t partner_counter;
  };
  static_assert(Motion::accelerated || sizeof(Record) == 64, "one cache line per particle");

  // ForcingContext
  [[nodiscard]] std::size_t particle_count() const override { return hot_.size(); }
  [[nodiscard]] double now() const override { return now_; }
  [[nodiscard]] Eigen::Vector2d velocity(std::size_t i) override;
  void set_velocity(std::size_t i, const Eigen::Vector2d& v) override;
  [[nodiscard]] Eigen::Vector2d acceleration(std::size_t i) const override;
  void set_acceleration(std::size_t i, const Eigen::Vector2d& a) override;
  Rng& rng() override { return rng_; }
  void add_injected_energy(double energy) override { tally_.energy_injected += energy; }

  void process_next();
  void process_collision(std::int32_t i, std::int32_t j);
  void process_crossing(std::int32_t i);
  /// Particle records of 64 bytes outgrow a 1 MB L2 cache above this N: below it the
  /// look-ahead's extra work costs more than the misses it saves (measured with
  /// gran-bench-forcing --paired).
  static constexpr std::size_t look_ahead_threshold = 16384;
  void predict(std::int32_t i);
  void predict_after_crossing(std::int32_t i, int axis, int direction);
  void scan_cell(std::int32_t i, int column, int row, double shift_x, double shift_y, double& best,
                 std::int32_t& partner, double horizon) const;
  /// One cell of a batched scan: its index and the scanning particle's position shifted to
  /// the cell's periodic image.
  struct ScanCell {
    int cell;
    double x, y;
  };
  [[nodiscard]] bool batched_scan() const { return !Motion::accelerated && grid_.capacity() == 4; }
  void scan_batch(std::int32_t i, const ScanCell* cells, int count, double& best,
                  std::int32_t& partner) const;
  /// Sets particle i's exit wall from its cell (cx, cy) and returns the local time of its next
  /// cell crossing. The caller passes the cell it has read: reading a.cell again after the
  /// exit is written into the same word would make the scan wait on that store.
  double set_crossing(std::int32_t i, int cx, int cy);
  void schedule(std::int32_t i, double t_crossing);
  void mark_changed(std::int32_t i);
  void repredict_changed(std::int32_t i, std::int32_t j);
  void synchronise(double t);
  void rebuild();
  void roll_aggregates(double t);
  void recompute_aggregates();

  [[nodiscard]] std::size_t internal(std::size_t id) const {
    return static_cast<std::size_t>(slot_.at(id));
  }
  /// The bath's particle numbers are the internal ones (see ForcingContext); checked.
  [[nodiscard]] std::size_t forcing_index(std::size_t i) const {
    if (i >= hot_.size()) {
      throw SimulationError("the forcing named particle " + std::to_string(i) + " of " +
                            std::to_string(hot_.size()));
    }
    return i;
  }

  CellGrid grid_;
  Restitution restitution_;
  Forcing* forcing_;
  std::vector<Record> hot_;
  std::vector<Eigen::Vector2i> image_;  ///< by internal index, like hot_
  std::vector<std::int32_t> id_;        ///< particle id of internal index k
  std::vector<std::int32_t> slot_;      ///< internal index of particle id
  EventCalendar calendar_;
  Rng rng_;
  double now_ = 0.0;
  double half_box_ = 0.0;

  // Aggregates for the thermal-energy integral and the work of accelerations:
  // K(t) = K + K1 tau + K2 tau^2 / 2, P(t) = P + A tau, tau = t - aggregate_time_.
  double aggregate_time_ = 0.0;
  double kinetic_ = 0.0, kinetic_rate_ = 0.0, kinetic_curvature_ = 0.0;
  Eigen::Vector2d momentum_{0.0, 0.0}, force_{0.0, 0.0};

  std::vector<std::int32_t> changed_;  ///< particles a bath changed during one collision
  bool in_start_ = false;

  IntervalTally tally_;
  EngineStatistics stats_;
  std::int64_t log_every_ = 0, log_phase_ = 0;
  std::vector<formats::CollisionRecord> log_;
  bool check_overlaps_ = false;
  std::function<void(std::int64_t, double)> progress_;
  /// Last: its forecast's state keeps it off the lines of the members every event reads.
  EventLookAhead<Record> look_ahead_{hot_, grid_, calendar_};
};

}  // namespace gran::sim
