// The checkpoint codec: decode(encode(x)) == x, the on-disk layout of version 1 (files written
// before the codec existed must still resume), and a clear refusal of words that do not fit.

#include <gtest/gtest.h>

#include <bit>
#include <string>
#include <vector>

#include "gran/formats/error.hpp"
#include "gran/sim/checkpoint.hpp"

namespace gran::sim {
namespace {

Checkpoint sample(std::size_t forcing_words, std::size_t accelerations) {
  Checkpoint c;
  c.collisions = 123456789;
  c.collision_log_phase = 42;
  c.forcing_rng = Rng(7, RngStream::forcing).state();
  for (std::size_t k = 0; k < forcing_words; ++k) c.forcing_state.push_back(0xabc0 + k);
  for (std::size_t i = 0; i < accelerations; ++i) {
    c.acceleration.emplace_back(0.25 * static_cast<double>(i) - 1.0, -1e-300);
  }
  return c;
}

/// The message of the FormatError that decoding `words` throws, or "" if it does not throw.
std::string refusal(const std::vector<std::uint64_t>& words, const CheckpointShape& shape) {
  try {
    (void)Checkpoint::decode(words, shape, "run.h5", 9);
  } catch (const formats::FormatError& e) {
    return e.what();
  }
  return {};
}

TEST(Checkpoint, DecodeOfEncodeIsTheIdentity) {
  for (const auto& [forcing, accelerations] :
       std::vector<std::pair<std::size_t, std::size_t>>{{0, 0}, {3, 0}, {0, 5}, {2, 4}}) {
    const Checkpoint c = sample(forcing, accelerations);
    const std::vector<std::uint64_t> words = c.encode();
    EXPECT_EQ(words.size(), c.shape().words());
    const Checkpoint back = Checkpoint::decode(words, c.shape(), "run.h5", 0);
    EXPECT_EQ(back, c) << forcing << " forcing words, " << accelerations << " accelerations";
    EXPECT_EQ(back.encode(), words);
  }
  // The comparison can fail: another state differs.
  Checkpoint other = sample(0, 0);
  other.collision_log_phase += 1;
  EXPECT_NE(other, sample(0, 0));
}

TEST(Checkpoint, Version1LayoutIsThatOfEarlierFiles) {
  // The words gran-sim has always written: magic "gran-ck1", collisions, log phase, the four
  // RNG words, the bath's words, then (a_x, a_y) bit patterns per particle.
  const Checkpoint c = sample(1, 1);
  const std::vector<std::uint64_t> words = c.encode();
  ASSERT_EQ(words.size(), 10U);
  EXPECT_EQ(words[0], 0x6772616e2d636b31ULL);
  EXPECT_EQ(words[1], 123456789U);
  EXPECT_EQ(words[2], 42U);
  for (std::size_t k = 0; k < 4; ++k) EXPECT_EQ(words[3 + k], c.forcing_rng[k]);
  EXPECT_EQ(words[7], 0xabc0U);
  EXPECT_EQ(words[8], std::bit_cast<std::uint64_t>(-1.0));
  EXPECT_EQ(words[9], std::bit_cast<std::uint64_t>(-1e-300));
}

TEST(Checkpoint, WordsThatDoNotFitAreRefusedNamingFileDatasetAndFrame) {
  const Checkpoint c = sample(2, 3);
  const CheckpointShape shape = c.shape();
  const std::vector<std::uint64_t> good = c.encode();
  ASSERT_EQ(refusal(good, shape), "");

  std::vector<std::uint64_t> truncated(good.begin(), good.end() - 1);
  std::vector<std::uint64_t> longer = good;
  longer.push_back(0);
  std::vector<std::uint64_t> foreign = good;
  foreign[0] = 0x1234;
  std::vector<std::uint64_t> newer = good;
  newer[0] = 0x6772616e2d636b32ULL;  // "gran-ck2"
  std::vector<std::uint64_t> zero_rng = good;
  for (std::size_t k = 3; k < 7; ++k) zero_rng[k] = 0;

  const std::vector<std::pair<std::vector<std::uint64_t>, std::string>> cases = {
      {{}, "found no words"},
      {truncated, "expected 15 words"},
      {longer, "found 16"},
      {foreign, "expected a gran-sim checkpoint"},
      {newer, "expected checkpoint version 1, found version '2'"},
      {zero_rng, "all zero"},
  };
  for (const auto& [words, what] : cases) {
    const std::string message = refusal(words, shape);
    EXPECT_EQ(message.rfind("run.h5: /checkpoint/state: frame 9: ", 0), 0U) << message;
    EXPECT_NE(message.find(what), std::string::npos) << message;
  }
  // The shape comes from the run: words of a run with other accelerations do not fit.
  EXPECT_NE(refusal(good, {2, 4}).find("expected 17 words"), std::string::npos);
}

}  // namespace
}  // namespace gran::sim
