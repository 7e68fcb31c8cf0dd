#pragma once
// Random numbers for gran-sim: xoshiro256** (Blackman & Vigna), 256-bit state, seeded through
// splitmix64. Every consumer draws from its own named stream derived from the one --seed, so
// adding draws in one consumer never changes another's numbers. The states are plain words and
// go into the per-frame checkpoint, which makes --resume exact.

#include <array>
#include <cmath>
#include <cstdint>
#include <numbers>

namespace gran::sim {

/// The table of stream ids (one per consumer). Ids are part of the file format's
/// reproducibility contract: never renumber, only append.
enum class RngStream : std::uint64_t {
  initial_state = 1,  ///< lattice velocities of a fresh run
  forcing = 2,        ///< the heat bath (kicks, bath draws, acceleration directions)
};

class Rng {
 public:
  static constexpr std::size_t state_words = 4;
  using State = std::array<std::uint64_t, state_words>;

  /// The stream `stream` of the run seeded with `seed`.
  Rng(std::uint64_t seed, RngStream stream) {
    std::uint64_t s = seed ^ (0xD1B54A32D192ED03ULL * static_cast<std::uint64_t>(stream));
    for (auto& word : state_) word = splitmix64(s);
  }
  explicit Rng(const State& state) : state_(state) {}

  /// Uniform 64-bit word (xoshiro256**).
  std::uint64_t next() {
    const std::uint64_t result = rotl(state_[1] * 5, 7) * 9;
    const std::uint64_t t = state_[1] << 17;
    state_[2] ^= state_[0];
    state_[3] ^= state_[1];
    state_[1] ^= state_[2];
    state_[0] ^= state_[3];
    state_[2] ^= t;
    state_[3] = rotl(state_[3], 45);
    return result;
  }

  /// Uniform in [0, 1), 53 random bits.
  double uniform() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }

  /// Uniform integer in [0, n), n > 0 (Lemire's multiply-shift; bias below 2^-64 * n).
  std::uint64_t below(std::uint64_t n) {
    __extension__ using Wide = unsigned __int128;  // GCC/Clang extension, silences -Wpedantic
    return static_cast<std::uint64_t>((static_cast<Wide>(next()) * n) >> 64);
  }

  /// Standard normal deviate (Box-Muller, one value per call so the state alone defines the
  /// stream - no cached second value to checkpoint).
  double normal() {
    const double u1 = 1.0 - uniform();  // (0, 1]: log is finite
    const double u2 = uniform();
    return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * std::numbers::pi * u2);
  }

  /// Uniform angle in [0, 2 pi).
  double angle() { return 2.0 * std::numbers::pi * uniform(); }

  /// Uniformly distributed direction (cos phi, sin phi), without trigonometry: a point
  /// uniform in the unit disk (rejection from the square, 4/pi tries on average), scaled to
  /// the circle, which avoids the sine and cosine of angle().
  std::array<double, 2> direction() {
    const auto [x, y, r2] = point_in_disk();
    const double inverse_r = 1.0 / std::sqrt(r2);
    return {x * inverse_r, y * inverse_r};
  }

  [[nodiscard]] const State& state() const { return state_; }
  void set_state(const State& state) { state_ = state; }

  static std::uint64_t splitmix64(std::uint64_t& x) {
    std::uint64_t z = (x += 0x9E3779B97F4A7C15ULL);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
    return z ^ (z >> 31);
  }

 private:
  /// direction()'s draws: a point uniform in the unit disk (not at its centre), and r^2.
  std::array<double, 3> point_in_disk() {
    for (;;) {
      const double x = 2.0 * uniform() - 1.0;
      const double y = 2.0 * uniform() - 1.0;
      const double r2 = x * x + y * y;
      if (r2 <= 1.0 && r2 > 1e-200) return {x, y, r2};
    }
  }

  static std::uint64_t rotl(std::uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }
  State state_{};
};

}  // namespace gran::sim
