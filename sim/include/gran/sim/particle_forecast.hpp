#pragma once
// Which particles a heat bath will change in the next few collisions, read off a copy of its
// random stream, so that the engine can fetch their data early (EventLookAhead).
//
// At large N the re-prediction of a kicked particle waits on a chain of cache misses - its
// record, its 9 cells' slots, its neighbours' records - that the event look-ahead cannot see
// coming: the particle is a random number. But the number is the next draw of the bath's
// stream, so a copy of the stream, run `depth` collisions ahead with the bath's own draws
// (Forcing::next_touched), names it early, and the engine follows one link of the chain per
// collision.
//
// The forecast draws from its copy only, never from the real stream, so it cannot change a
// trajectory. It is exact unless the bath's real draw had to draw again to avoid a collider
// (probability about 4/N per collision for white noise), which the copy, not knowing the
// colliders, could not foresee: it notices at the next collision, whose stream state then
// differs from the one foreseen, and starts over from the real stream. The same check covers
// the first collision, a resumed run and a bath moved to another engine.

#include <array>
#include <cstddef>
#include <span>
#include <vector>

#include "gran/sim/forcing.hpp"
#include "gran/sim/random.hpp"

namespace gran::sim {

class ParticleForecast {
 public:
  /// Collisions foreseen: one per link of the chain (record, slots, neighbours).
  static constexpr std::size_t depth = 3;

  /// Call right before bath.after_collision(), with the stream the bath will draw from and
  /// the particle count n. Calls hint(particles, d) for d = 1 ... depth with the particles
  /// the bath will change d collisions after this one (this one is d = 0: no hint, its data
  /// was fetched before). Does nothing for a bath whose next_touched() returns false.
  template <class Hint>
  void step(const Forcing& bath, std::size_t n, const Rng& rng, Hint&& hint) {
    if (silent_) return;
    if (foreseen_[next_].start != rng.state()) {  // first call, or a redraw: start over
      shadow_ = rng;
      for (std::size_t d = 0; d < depth; ++d) {
        if (!foresee((next_ + d) % depth, bath, n)) {
          silent_ = true;
          return;
        }
      }
    }
    foresee(next_, bath, n);  // this collision's entry becomes the one `depth` collisions ahead
    next_ = (next_ + 1) % depth;
    for (std::size_t d = 0; d < depth; ++d) {
      hint(std::span<const std::size_t>(foreseen_[(next_ + d) % depth].particles),
           static_cast<int>(d) + 1);
    }
  }

 private:
  struct Foreseen {
    Rng::State start{};  ///< the stream's state before the collision's draws (all zero: none)
    std::vector<std::size_t> particles;
  };

  bool foresee(std::size_t slot, const Forcing& bath, std::size_t n) {
    Foreseen& f = foreseen_[slot];
    f.start = shadow_.state();
    return bath.next_touched(shadow_, n, f.particles);
  }

  std::array<Foreseen, depth> foreseen_{};  ///< a ring; next_ is the coming collision
  std::size_t next_ = 0;
  Rng shadow_{Rng::State{}};  ///< the copy of the stream, after the last collision foreseen
  bool silent_ = false;       ///< the bath changes no particle but the colliders
};

}  // namespace gran::sim
