#include "gran/sim/checkpoint.hpp"

#include <algorithm>
#include <bit>
#include <cstdio>

#include "gran/formats/error.hpp"

namespace gran::sim {

namespace {

constexpr std::uint64_t magic_prefix = 0x6772616e2d636b00ULL;  // "gran-ck" and the version digit
constexpr std::uint64_t version_mask = 0xffULL;
constexpr std::size_t fixed_words = 3 + Rng::state_words;
constexpr const char* dataset = "/checkpoint/state";

constexpr std::uint64_t magic_of(int version) {
  return magic_prefix | static_cast<std::uint64_t>('0' + version);
}

std::string hex(std::uint64_t word) {
  char text[24];
  std::snprintf(text, sizeof text, "0x%016llx", static_cast<unsigned long long>(word));
  return text;
}

}  // namespace

std::size_t CheckpointShape::words() const {
  return fixed_words + forcing_words + 2 * accelerations;
}

CheckpointShape Checkpoint::shape() const {
  return {forcing_state.size(), acceleration.size()};
}

std::vector<std::uint64_t> Checkpoint::encode() const {
  std::vector<std::uint64_t> words;
  words.reserve(shape().words());
  words.push_back(magic_of(version));
  words.push_back(static_cast<std::uint64_t>(collisions));
  words.push_back(static_cast<std::uint64_t>(collision_log_phase));
  words.insert(words.end(), forcing_rng.begin(), forcing_rng.end());
  words.insert(words.end(), forcing_state.begin(), forcing_state.end());
  for (const Eigen::Vector2d& a : acceleration) {
    words.push_back(std::bit_cast<std::uint64_t>(a.x()));
    words.push_back(std::bit_cast<std::uint64_t>(a.y()));
  }
  return words;
}

Checkpoint Checkpoint::decode(std::span<const std::uint64_t> words, const CheckpointShape& expected,
                              const std::string& file, std::size_t frame) {
  const std::string row = "frame " + std::to_string(frame) + ": ";
  auto fail = [&](const std::string& what) {
    throw formats::FormatError(file, dataset, row + what);
  };
  if (words.empty()) fail("expected a gran-sim checkpoint, found no words");
  if ((words[0] & ~version_mask) != magic_prefix) {
    fail("expected a gran-sim checkpoint (first word \"gran-ck" + std::to_string(version) +
         "\" = " + hex(magic_of(version)) + "), found " + hex(words[0]));
  }
  if (words[0] != magic_of(version)) {
    const auto digit = static_cast<char>(words[0] & version_mask);
    fail("expected checkpoint version " + std::to_string(version) + ", found version '" +
         std::string(1, digit) + "' (written by another gran-sim; resume it with that one)");
  }
  if (words.size() != expected.words()) {
    fail("expected " + std::to_string(expected.words()) + " words (" + std::to_string(fixed_words) +
         " + " + std::to_string(expected.forcing_words) + " of the forcing + 2 x " +
         std::to_string(expected.accelerations) + " accelerations), found " +
         std::to_string(words.size()));
  }
  Checkpoint c;
  c.collisions = static_cast<std::int64_t>(words[1]);
  c.collision_log_phase = static_cast<std::int64_t>(words[2]);
  if (c.collisions < 0 || c.collision_log_phase < 0) {
    fail("expected non-negative collision counts, found " + std::to_string(c.collisions) + " and " +
         std::to_string(c.collision_log_phase));
  }
  std::copy_n(words.begin() + 3, Rng::state_words, c.forcing_rng.begin());
  if (std::all_of(c.forcing_rng.begin(), c.forcing_rng.end(), [](auto w) { return w == 0; })) {
    fail("expected a forcing generator state, found all zero (xoshiro256** would stay at 0)");
  }
  const auto forcing = words.subspan(fixed_words, expected.forcing_words);
  c.forcing_state.assign(forcing.begin(), forcing.end());
  const auto accelerations = words.subspan(fixed_words + expected.forcing_words);
  c.acceleration.reserve(expected.accelerations);
  for (std::size_t i = 0; i < expected.accelerations; ++i) {
    c.acceleration.emplace_back(std::bit_cast<double>(accelerations[2 * i]),
                                std::bit_cast<double>(accelerations[2 * i + 1]));
  }
  return c;
}

}  // namespace gran::sim
