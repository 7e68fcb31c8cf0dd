#pragma once
// Which particles a bath will change in the next few collisions, read off a copy of its random
// stream, so that the engine can fetch their data early (ForcingContext::anticipate).
//
// At large N the re-prediction of a kicked particle waits on a chain of cache misses - its
// record, its 9 cells' slots, its neighbours' records - that the engine's event look-ahead
// cannot see coming: the particle is a random number. But the number is the next draw of the
// bath's stream, so a copy of the stream, run `depth` collisions ahead with the bath's own
// draw, names it early, and the engine follows one link of the chain per collision.
//
// The forecast draws from its copy only, never from the real stream, so it cannot change a
// trajectory. It is exact unless the bath's real draw had to draw again to avoid a collider
// (probability about 4/N per collision), which the copy, not knowing the colliders, could not
// foresee: it notices at the next collision, whose stream state then differs from the one
// foreseen, and starts over from the real stream. The same check covers a resumed run and a
// bath moved to another engine.

#include <array>
#include <cstddef>
#include <vector>

#include "gran/sim/forcing.hpp"
#include "gran/sim/random.hpp"

namespace gran::sim {

/// The forecast for a bath that changes a few particles per collision.
class ParticleForecast {
 public:
  /// Collisions foreseen: one per link of the chain (record, slots, neighbours).
  static constexpr std::size_t depth = 3;

  /// Call at the start of Forcing::after_collision, before the bath's own draws.
  /// `draw(rng, particles)` must make exactly the draws the bath makes for one collision when
  /// no particle is to be avoided, and put the particles it picks in `particles` (cleared
  /// first). Hints the particles of the next `depth` collisions to the engine; does nothing
  /// if the engine takes no hints.
  template <class Draw>
  void step(ForcingContext& ctx, Draw&& draw) {
    if (!ctx.anticipates()) return;
    const Rng& rng = ctx.rng();
    if (foreseen_[next_].start != rng.state()) {  // first call, or a redraw: start over
      shadow_ = rng;
      for (std::size_t d = 0; d < depth; ++d) foresee((next_ + d) % depth, draw);
    }
    foresee(next_, draw);  // this collision's entry becomes the one `depth` collisions ahead
    next_ = (next_ + 1) % depth;
    for (std::size_t d = 0; d < depth; ++d) {
      ctx.anticipate(foreseen_[(next_ + d) % depth].particles, static_cast<int>(d) + 1);
    }
  }

 private:
  struct Foreseen {
    Rng::State start{};  ///< the stream's state before the collision's draws (all zero: none)
    std::vector<std::size_t> particles;
  };

  template <class Draw>
  void foresee(std::size_t slot, Draw& draw) {
    Foreseen& f = foreseen_[slot];
    f.start = shadow_.state();
    f.particles.clear();
    draw(shadow_, f.particles);
  }

  std::array<Foreseen, depth> foreseen_{};  ///< a ring; next_ is the coming collision
  std::size_t next_ = 0;
  Rng shadow_{Rng::State{}};  ///< the copy of the stream, after the last collision foreseen
};

}  // namespace gran::sim
