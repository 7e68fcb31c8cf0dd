#pragma once
// The engine's look-ahead: software prefetching of the data the coming events will read,
// behind one hook per point of the event loop. The engine calls the hooks and knows nothing
// else about prefetching; the look-ahead only reads the engine's data and issues prefetches,
// so it changes the speed, never the trajectory.
//
// At large N every event waits on a chain of cache misses: calendar levels 1 and 0, the
// particle's record, the slots and counts of the 9 cells its event scans, the records of the
// particles in them. Two sources name the next chain before it is needed:
//  - The calendar's runner-up (EventCalendar::RunnerUp). on_pop() finds, on the way down to
//    the earliest event, the node holding the event after it, and each event then takes that
//    search three steps, each reading what the step before prefetched: (1) calendar level 1,
//    then the level-0 group and the 8 records below it; (2) level 0, then the slots and counts
//    of the 9 cells the event scans (around the cell it enters, for a crossing); (3) those
//    slots, then the records of the particles in them. The step hooks sit between the
//    current event's own misses (after the particles are advanced or moved, after each
//    prediction), so the next event starts with its data in cache. A wrong guess costs a few
//    loads.
//  - The heat bath's forecast (ParticleForecast). on_forcing() names the particles the bath
//    will change 1, 2 and 3 collisions from now and fetches one link of each one's chain per
//    collision, the farther the collision the earlier the link: 3 ahead its record and
//    calendar leaf, 2 its cells' slots and counts, 1 its neighbours' records.

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <span>
#include <type_traits>
#include <utility>
#include <vector>

#include "gran/sim/cell_grid.hpp"
#include "gran/sim/event_calendar.hpp"
#include "gran/sim/forcing.hpp"
#include "gran/sim/motion.hpp"
#include "gran/sim/particle_forecast.hpp"
#include "gran/sim/prefetch.hpp"
#include "gran/sim/random.hpp"

namespace gran::sim {

/// The look-ahead over the engine's particle records (`Record`: a motion policy's particle
/// with its event, t_collision), cell grid and calendar, which it reads through references:
/// the engine that owns all four is neither copied nor moved. Disabled, every hook but
/// on_pop() does nothing and on_pop() is a plain EventCalendar::top().
template <class Record>
class EventLookAhead {
 public:
  EventLookAhead(const std::vector<Record>& records, const CellGrid& grid,
                 const EventCalendar& calendar)
      : records_(records), grid_(grid), calendar_(calendar) {}

  /// Switches the look-ahead on or off from the next event on; speed only.
  void enable(bool on) {
    enabled_ = on;
    runner_ = EventCalendar::RunnerUp{};
  }
  [[nodiscard]] bool enabled() const { return enabled_; }

  /// The event loop pops the earliest event: returns it and, enabled, starts the search for
  /// the one after it.
  [[nodiscard]] EventCalendar::Entry on_pop() {
    if (!enabled_) return calendar_.top();
    const EventCalendar::Entry top = calendar_.top(runner_, partner_gap);
    calendar_.start_search(runner_);
    return top;
  }
  /// The popped collision is stale (its partner changed since the prediction); the engine
  /// re-predicts the particle next.
  void on_stale() { step(); }
  /// The colliding pair has been advanced to the contact; the collision rule comes next.
  void on_collision() { step(); }
  /// The crossing particle is in its new cell; its prediction comes next.
  void on_crossing() { step(); }
  /// A particle of the event has been re-predicted.
  void on_predicted() { step(); }
  /// The end of an event with one prediction (a crossing, a stale event): its third step.
  void on_event_end() { step(); }
  /// The bath is about to act on a collision and will draw from `rng`, N = records.size().
  void on_forcing(const Forcing& bath, const Rng& rng) {
    if (enabled_) forecast(bath, rng);
  }

 private:
  /// A collision predicted by both partners is in the calendar twice, a few rounding errors
  /// of the clock apart (1e-13 at |x| ~ L ~ 400); the search skips the second entry, which
  /// this collision replaces. Events of different particles are 1e-6 apart at N = 1e5.
  static constexpr double partner_gap = 1e-9;

  /// Out of line: the collision handler it is called from stays small.
  [[gnu::noinline]] void forecast(const Forcing& bath, const Rng& rng) {
    forecast_.step(bath, records_.size(), rng,
                   [this](std::span<const std::size_t> particles, int collisions_ahead) {
                     fetch_link(particles, collisions_ahead);
                   });
  }

  /// One step of the runner-up's search (see the top of the file).
  void step() {
    if (!(runner_.time < infinite_time)) return;
    if (runner_.level > 1) {
      if (calendar_.step_down(runner_) && runner_.level == 1) {
        // The 8 records below: one of them is the runner-up's (8 adjacent lines).
        const std::size_t first = runner_.node * EventCalendar::arity;
        const std::size_t end = std::min(first + EventCalendar::arity, records_.size());
        for (std::size_t k = first; k < end; ++k) prefetch(&records_[k]);
      }
      return;
    }
    if (runner_.level == 1) {
      if (calendar_.step_down(runner_)) {
        const auto [cx, cy] = scanned_cell(records_[runner_.node], runner_.time);
        prefetch_neighbourhood(cx, cy);
      }
      return;
    }
    const auto [cx, cy] = scanned_cell(records_[runner_.node], runner_.time);
    prefetch_neighbours(cx, cy);
    runner_.time = infinite_time;
  }

  /// The cell (column, row) around which particle a's event at `time` scans: its own for a
  /// collision, the one it enters for a cell crossing.
  [[nodiscard]] std::pair<int, int> scanned_cell(const Record& a, double time) const {
    if (a.t_collision == time) return {a.cell.column(), a.cell.row()};
    // A crossing: the cells around the one it enters (which include the one it leaves).
    int cx = a.cell.column();
    int cy = a.cell.row();
    int& c = a.cell.exit_axis() == 0 ? cx : cy;
    c = grid_.neighbour(c, a.cell.exit_direction() > 0 ? 2 : 0);
    return {cx, cy};
  }

  /// Prefetches the slots and counts of the 9 cells around cell (cx, cy): per row of 3, the
  /// slots of the first and the last cell (16 bytes each, so a row spans one or two lines; at
  /// the box edge the middle is left out) and the middle cell's count (3 bytes a row, in one
  /// line but rarely).
  void prefetch_neighbourhood(int cx, int cy) const {
    const int m = grid_.cells_per_side();
    for (int ky = 0; ky < 3; ++ky) {
      const int row = grid_.neighbour(cy, ky) * m;
      prefetch(grid_.members(row + grid_.neighbour(cx, 0)));
      prefetch(grid_.members(row + grid_.neighbour(cx, 2)));
      prefetch(grid_.count_address(row + cx));
    }
  }

  /// Prefetches the records of the particles in the 9 cells around cell (cx, cy) (reads their
  /// slots and counts). Every slot of the 9 cells, used or not: a slot beyond its cell's count
  /// is masked to particle 0, whose line soon stays in L1, so there is no loop of
  /// unpredictable length per cell for the branch predictor to miss.
  void prefetch_neighbours(int cx, int cy) const {
    const auto fetch = [this, cx, cy](auto capacity) {
      const int m = grid_.cells_per_side();
      for (int ky = 0; ky < 3; ++ky) {
        const int row = grid_.neighbour(cy, ky) * m;
        for (int kx = 0; kx < 3; ++kx) {
          const int cell = row + grid_.neighbour(cx, kx);
          const std::int32_t* members = grid_.members(cell);
          const int n = grid_.count(cell);
          for (int k = 0; k < capacity; ++k) {
            const std::size_t used = 0U - static_cast<std::size_t>(k < n);
            prefetch(&records_[static_cast<std::size_t>(members[k]) & used]);
          }
        }
      }
    };
    if (grid_.capacity() == 4) {
      fetch(std::integral_constant<int, 4>{});  // cells of side below 1.41 sigma: the usual
    } else {
      fetch(grid_.capacity());
    }
  }

  /// One link of the chain of each particle the bath will change `collisions_ahead`
  /// collisions from now (see the top of the file). Numbers out of range are ignored.
  void fetch_link(std::span<const std::size_t> particles, int collisions_ahead) const {
    for (const std::size_t k : particles) {
      if (k >= records_.size()) continue;
      const Record& a = records_[k];
      if (collisions_ahead >= 3) {
        prefetch(&a);
        calendar_.prefetch_leaf(k);
      } else if (collisions_ahead == 2) {
        prefetch_neighbourhood(a.cell.column(), a.cell.row());
      } else {
        prefetch_neighbours(a.cell.column(), a.cell.row());
      }
    }
  }

  const std::vector<Record>& records_;
  const CellGrid& grid_;
  const EventCalendar& calendar_;
  bool enabled_ = false;
  EventCalendar::RunnerUp runner_;  ///< the guess at the next event, and the search's place
  ParticleForecast forecast_;
};

}  // namespace gran::sim
