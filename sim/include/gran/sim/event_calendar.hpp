#pragma once
// The event calendar: one scheduled event time per particle in an 8-ary min-tree. Level 0
// holds the particles' times, each node above the minimum of its 8 children - one cache line
// of 8 doubles (the storage is cache-line aligned, so no group straddles two lines), reduced
// with independent comparisons. Rescheduling a particle walks up from its leaf and recomputes
// a node from its 8 children only when the changed child held the minimum and got later
// (otherwise one comparison settles it); it stops at the first node that does not change. The
// next event is found by descending from the root to the leftmost child equal to its parent
// (SSE2 compares, 4 per level, where available). For N = 112768 that is 6 levels and about 9
// bytes per particle. Ties go to the lowest index (deterministic).

#include <bit>
#include <cstdint>
#include <limits>
#include <vector>

#include "gran/sim/cache_aligned.hpp"
#include "gran/sim/prefetch.hpp"

#ifdef __SSE2__
#include <emmintrin.h>
#endif

namespace gran::sim {

class EventCalendar {
 public:
  struct Entry {
    double time;         ///< sigma/v0 on the engine's local clock
    std::int32_t index;  ///< particle
  };

  explicit EventCalendar(std::size_t count = 0) { reset(count); }

  /// All times +infinity.
  void reset(std::size_t count) {
    offset_.clear();
    std::size_t total = 0;
    std::size_t size = count;
    do {
      const std::size_t padded = (size + arity - 1) / arity * arity;
      offset_.push_back(total);
      total += padded;
      size = padded / arity;
    } while (size > 1);
    offset_.push_back(total);  // the root
    total += 1;
    time_.assign(total, infinity);
  }

  /// Reschedules particle i at `time`, O(log_8 N). A node is recomputed from its 8 children
  /// only when the child that changed held its minimum and got later; otherwise the new
  /// minimum is known from the comparison with the node (earlier: it is the child's value;
  /// later, and it was not the minimum: nothing changes), which is the common case.
  void update(std::size_t i, double time) {
    double* t = time_.data();
    double old = t[i];
    t[i] = time;
    const std::size_t levels = offset_.size() - 1;
    for (std::size_t level = 0; level < levels; ++level) {
      const std::size_t group = i & ~(arity - 1);
      i /= arity;
      double& parent = t[offset_[level + 1] + i];
      double m = time;
      if (!(time < parent)) {
        if (old != parent) return;
        m = minimum(t + offset_[level] + group);
        if (m == parent) return;
      }
      old = parent;
      parent = m;
      time = m;
    }
  }

  /// The earliest event (time, particle): the leftmost leaf holding the root's time.
  [[nodiscard]] Entry top() const { return descend_to_top<false>(nullptr); }

  /// A search for the event after the earliest, run a step at a time so that its cache misses
  /// overlap the work on the current event (see Engine::look_ahead). Only a guess, used for
  /// prefetching: the calendar changes between steps, and a step that no longer finds the
  /// time gives up.
  struct RunnerUp {
    double time = infinity;
    std::size_t level = 0;  ///< the node holding `time` is at this level (0: a particle)
    std::size_t node = 0;
  };

  /// top(), and in `runner` the node holding the earliest time later than the top's by more
  /// than `gap` among the siblings on the way down (a collision predicted by both partners
  /// is in the calendar twice, at nearly the same time; the gap skips the partner, whose
  /// event the collision will replace). +inf if there is none.
  [[nodiscard]] Entry top(RunnerUp& runner, double gap) const {
    runner = RunnerUp{};
    return descend_to_top<true>(&runner, gap);
  }

  /// One step of the runner-up's search: reads the children of its node (prefetched by the
  /// step before) and moves to the one holding its time, then prefetches the children of
  /// that one. Returns false, leaving `runner.time` = +inf, when the time has gone.
  bool step_down(RunnerUp& runner) const {
    const double* group = time_.data() + offset_[runner.level - 1] + runner.node * arity;
    const unsigned equal = holding(group, runner.time);
    if (equal == 0) {
      runner.time = infinity;
      return false;
    }
    runner.node = runner.node * arity + static_cast<std::size_t>(std::countr_zero(equal));
    --runner.level;
    prefetch_below(runner);
    return true;
  }

  /// Takes the runner-up's search through the levels small enough to stay in L1 (16 kB:
  /// all but the lowest two at N = 112768) at once, then prefetches the group it reads next.
  void start_search(RunnerUp& runner) const {
    constexpr std::size_t cached = 2048;  // doubles
    while (runner.level > 0 && offset_[runner.level] - offset_[runner.level - 1] <= cached &&
           step_down(runner)) {
    }
    prefetch_below(runner);
  }

  /// Prefetches the children of the runner-up's node (nothing at a particle).
  void prefetch_below(const RunnerUp& runner) const {
    if (runner.level > 0) {
      prefetch(time_.data() + offset_[runner.level - 1] + runner.node * arity);
    }
  }

  /// Prefetches the two lowest groups on particle i's way up (update's likely misses).
  void prefetch_leaf(std::size_t i) const {
    prefetch(time_.data() + i);
    if (offset_.size() > 2) prefetch(time_.data() + offset_[1] + i / arity);
  }

  /// Children per node: node g of level 1 is the minimum of particles 8 g ... 8 g + 7.
  static constexpr std::size_t arity = 8;

  /// The earliest time alone (the root), O(1).
  [[nodiscard]] double next_time() const { return time_[offset_.back()]; }

  [[nodiscard]] std::size_t memory_bytes() const { return time_.capacity() * sizeof(double); }

  /// The smallest of the 8 doubles at `group` above `threshold` (+inf if none), and bit k set
  /// if group[k] == value: the descent's kernels, in SSE2 where available; the portable forms
  /// are the reference the SSE2 forms are tested against.
#ifdef __SSE2__
  static double minimum_above(const double* g, double threshold) {
    return minimum_above_sse2(g, threshold);
  }
  static unsigned holding(const double* g, double value) {
    return holding_sse2(g, value);
  }
#else
  static double minimum_above(const double* g, double threshold) {
    return minimum_above_scalar(g, threshold);
  }
  static unsigned holding(const double* g, double value) {
    return holding_scalar(g, value);
  }
#endif
  static double minimum_above_scalar(const double* group, double threshold) {
    double m = infinity;
    for (unsigned k = 0; k < arity; ++k) m = group[k] > threshold && group[k] < m ? group[k] : m;
    return m;
  }
  static unsigned holding_scalar(const double* group, double value) {
    unsigned bits = 0;
    for (unsigned k = 0; k < arity; ++k) bits |= static_cast<unsigned>(group[k] == value) << k;
    return bits;
  }
#ifdef __SSE2__
  static double minimum_above_sse2(const double* group, double threshold) {
    const __m128d floor = _mm_set1_pd(threshold);
    const __m128d none = _mm_set1_pd(infinity);
    __m128d m = none;
    for (unsigned k = 0; k < arity; k += 2) {
      const __m128d v = _mm_loadu_pd(group + k);
      const __m128d above = _mm_cmpgt_pd(v, floor);
      m = _mm_min_pd(m, _mm_or_pd(_mm_and_pd(above, v), _mm_andnot_pd(above, none)));
    }
    m = _mm_min_sd(m, _mm_unpackhi_pd(m, m));
    return _mm_cvtsd_f64(m);
  }
  static unsigned holding_sse2(const double* group, double value) {
    unsigned bits = 0;
    const __m128d v = _mm_set1_pd(value);
    for (unsigned k = 0; k < arity; k += 2) {
      const __m128d equal = _mm_cmpeq_pd(_mm_loadu_pd(group + k), v);
      bits |= static_cast<unsigned>(_mm_movemask_pd(equal)) << k;
    }
    return bits;
  }
#endif

 private:
  template <bool track>
  [[nodiscard]] Entry descend_to_top(RunnerUp* runner, double gap = 0.0) const {
    const double* t = time_.data();
    const double best = t[offset_.back()];
    const double threshold = best + gap;
    std::size_t i = 0;
    for (std::size_t level = offset_.size() - 1; level-- > 0;) {
      const double* group = t + offset_[level] + i * arity;
      if constexpr (track) {
        const double later = minimum_above(group, threshold);
        if (later < runner->time) {
          runner->time = later;
          runner->level = level;
          runner->node =
              i * arity + static_cast<std::size_t>(std::countr_zero(holding(group, later)));
        }
      }
      const unsigned equal = holding(group, best);
      i = i * arity + static_cast<std::size_t>(std::countr_zero(equal | (1U << (arity - 1))));
    }
    return {best, static_cast<std::int32_t>(i)};
  }

  /// The smallest of 8 children, with independent comparisons.
  static double minimum(const double* group) {
    const double a = group[0] < group[1] ? group[0] : group[1];
    const double b = group[2] < group[3] ? group[2] : group[3];
    const double c = group[4] < group[5] ? group[4] : group[5];
    const double d = group[6] < group[7] ? group[6] : group[7];
    const double ab = a < b ? a : b;
    const double cd = c < d ? c : d;
    return ab < cd ? ab : cd;
  }
  static constexpr double infinity = std::numeric_limits<double>::infinity();
  std::vector<std::size_t> offset_;  ///< start of each level in time_; the last is the root
  CacheAlignedVector<double> time_;  ///< each group of 8 children is one cache line
};

}  // namespace gran::sim
