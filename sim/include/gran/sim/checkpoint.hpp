#pragma once
// The per-frame checkpoint of a gran-sim run (/checkpoint/state, one row of uint64 words per
// frame): the state that the frame itself does not hold and that a resume needs to continue bit
// for bit. The only place that knows the layout of the words.
//
// Layout, version 1 (W = 7 + forcing words + 2 A words):
//   [0]        "gran-ck" followed by the version digit ('1'), as one big-endian word
//   [1]        collisions since frame 0
//   [2]        collision-log phase (collisions counted by the log's stride)
//   [3 .. 6]   state of the RngStream::forcing generator
//   then       Forcing::save_state() words
//   then       A accelerations as the bit patterns of (a_x, a_y), v0^2/sigma (A = N under
//              accelerated motion, 0 otherwise)

#include <Eigen/Core>
#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "gran/sim/random.hpp"

namespace gran::sim {

/// The sizes a run's checkpoint must have; they follow from the run, not from the words.
struct CheckpointShape {
  std::size_t forcing_words = 0;  ///< Forcing::state_words()
  std::size_t accelerations = 0;  ///< N under accelerated motion, else 0

  [[nodiscard]] std::size_t words() const;
};

struct Checkpoint {
  static constexpr int version = 1;

  std::int64_t collisions = 0;           ///< since frame 0
  std::int64_t collision_log_phase = 0;  ///< see Engine::collision_log_phase
  Rng::State forcing_rng{};
  std::vector<std::uint64_t> forcing_state;   ///< Forcing::save_state() words
  std::vector<Eigen::Vector2d> acceleration;  ///< per particle; empty for ballistic motion

  [[nodiscard]] CheckpointShape shape() const;
  [[nodiscard]] std::vector<std::uint64_t> encode() const;

  /// Decodes row `frame` of /checkpoint/state in `file`. Throws formats::FormatError naming the
  /// file, the dataset and the frame for words of another producer, another version or another
  /// size than `expected`.
  static Checkpoint decode(std::span<const std::uint64_t> words, const CheckpointShape& expected,
                           const std::string& file, std::size_t frame);

  bool operator==(const Checkpoint&) const = default;
};

}  // namespace gran::sim
