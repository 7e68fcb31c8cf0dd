#pragma once
// The event calendar: a complete binary tournament tree over the particles, one scheduled
// event per particle. Each node holds the earliest (time, particle) of its subtree, so the
// next event is the root and rescheduling one particle walks one leaf-to-root path, stopping
// as soon as a node does not change. Nodes are 16 bytes and siblings adjacent, which keeps the
// walk in few cache lines. Ties break towards the lower node (deterministic).

#include <cstdint>
#include <limits>
#include <vector>

namespace gran::sim {

class EventCalendar {
 public:
  struct Entry {
    double time;         ///< sigma/v0 on the engine's local clock
    std::int32_t index;  ///< particle
    std::int32_t pad;
  };

  explicit EventCalendar(std::size_t count = 0) { reset(count); }

  /// All times +infinity.
  void reset(std::size_t count) {
    n_ = count;
    nodes_.assign(2 * count, Entry{std::numeric_limits<double>::infinity(), 0, 0});
    for (std::size_t i = 0; i < count; ++i) nodes_[count + i].index = static_cast<std::int32_t>(i);
    rebuild();
  }

  /// Sets the leaf time of particle i without updating the tree (call rebuild() after a batch).
  void set_unsorted(std::size_t i, double time) { nodes_[n_ + i].time = time; }

  /// Recomputes every internal node, O(N).
  void rebuild() {
    for (std::size_t k = n_ - 1; k >= 1 && k < n_; --k) nodes_[k] = earlier(2 * k);
  }

  /// Reschedules particle i at `time`, O(log N).
  void update(std::size_t i, double time) {
    std::size_t k = n_ + i;
    nodes_[k].time = time;
    while (k > 1) {
      k >>= 1;
      const Entry& best = earlier(2 * k);
      if (nodes_[k].index == best.index && nodes_[k].time == best.time) break;
      nodes_[k] = best;
    }
  }

  /// The earliest event (time, particle).
  /// Precondition: at least one particle. (With one particle the root is its leaf.)
  [[nodiscard]] const Entry& top() const { return nodes_[1]; }
  [[nodiscard]] double time_of(std::size_t i) const { return nodes_[n_ + i].time; }
  [[nodiscard]] std::size_t memory_bytes() const { return nodes_.capacity() * sizeof(Entry); }

 private:
  /// The earlier of siblings left = nodes_[k], right = nodes_[k + 1].
  [[nodiscard]] const Entry& earlier(std::size_t left) const {
    return nodes_[left + 1].time < nodes_[left].time ? nodes_[left + 1] : nodes_[left];
  }
  std::size_t n_ = 0;
  std::vector<Entry> nodes_;
};

}  // namespace gran::sim
