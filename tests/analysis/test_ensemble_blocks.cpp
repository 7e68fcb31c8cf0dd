// Blocks within each series (block_average.hpp) and compute objects' append(): the layout an
// ensemble of seeds reduces over. Exact comparisons: the same sums in the same order.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

#include "corr_test_support.hpp"
#include "gran/analysis/block_average.hpp"
#include "gran/analysis/collision_distribution.hpp"
#include "gran/analysis/compute.hpp"
#include "gran/analysis/flow_field.hpp"
#include "gran/analysis/structure_factor.hpp"
#include "gran/analysis/velocity_correlation.hpp"

namespace gran::analysis {
namespace {

static_assert(ComputeObject<VelocityCorrelation>);
static_assert(ComputeObject<FlowField>);
static_assert(ComputeObject<CollisionDistribution>);
static_assert(ComputeObject<StructureFactor>);

TEST(BlocksWithin, OneSeriesCutsTheBlocksOfBlockRatio) {
  const std::vector<std::size_t> lengths{23};
  const auto blocks = blocks_within(lengths, 4);
  ASSERT_EQ(blocks.size(), 4u);
  EXPECT_EQ(blocks[0].begin, 0u);
  EXPECT_EQ(blocks[3].end, 20u);  // 23 / 4 = 5 per block, the tail of 3 dropped
  std::mt19937_64 rng(3);
  std::normal_distribution<double> normal(1.0, 0.3);
  std::vector<double> num(23), den(23);
  for (std::size_t k = 0; k < 23; ++k) {
    num[k] = normal(rng);
    den[k] = 1.0 + 0.1 * static_cast<double>(k % 3);
  }
  const MeanError by_count = block_ratio(num, den, 4);
  const MeanError by_ranges = block_ratio(num, den, blocks);
  EXPECT_EQ(by_count.mean, by_ranges.mean);
  EXPECT_EQ(by_count.error, by_ranges.error);
}

TEST(BlocksWithin, BlocksNeverStraddleTwoSeries) {
  const std::vector<std::size_t> lengths{7, 10};
  const auto blocks = blocks_within(lengths, 3);
  ASSERT_EQ(blocks.size(), 6u);
  EXPECT_EQ(blocks[2].end, 6u);    // first series: 2 per block, frame 6 dropped
  EXPECT_EQ(blocks[3].begin, 7u);  // second series starts at its own first sample
  EXPECT_EQ(blocks[5].end, 16u);   // 3 per block, frame 16 dropped
  EXPECT_THROW((void)blocks_within(std::vector<std::size_t>{7, 2}, 3), std::invalid_argument);
}

/// `frames` frames of `particles` disks at random positions in a box of 12 sigma with Gaussian
/// velocities of standard deviation `scale`, into any compute object that takes frames.
template <class Compute>
void add_random_frames(Compute& compute, std::size_t frames, std::size_t particles, double scale,
                       std::mt19937_64& rng) {
  std::normal_distribution<double> normal(0.0, 1.0);
  for (std::size_t f = 0; f < frames; ++f) {
    formats::Frame frame = test::random_positions(particles, 12.0, rng);
    frame.velocity.resize(frame.size());
    for (auto& v : frame.velocity) v = {scale * normal(rng), scale * normal(rng)};
    compute.accumulate(frame);
  }
}

/// Two "seeds" of random frames (a: `frames_a` at velocity scale 1, b: `frames_b` at 1.5) and
/// their ensemble, a then b appended to an empty object.
template <class Compute>
struct TwoSeeds {
  Compute a, b, ensemble;
  template <class Config>
  TwoSeeds(const Config& config, std::size_t frames_a, std::size_t frames_b, std::size_t particles,
           std::uint64_t seed)
      : a(config), b(config), ensemble(config) {
    std::mt19937_64 rng(seed);
    add_random_frames(a, frames_a, particles, 1.0, rng);
    add_random_frames(b, frames_b, particles, 1.5, rng);
    ensemble.append(a);
    ensemble.append(b);
  }
};

// Two seeds appended: the result's temperature error is the spread of the 2 x K block means,
// each block inside one seed.
TEST(Append, CorrelationErrorsComeFromBlocksWithinEachSeed) {
  VelocityCorrelationConfig config;
  config.dr = 1.0;
  config.r_max = 4.0;
  config.method = CorrelationMethod::exact;
  const TwoSeeds<VelocityCorrelation> seeds(config, 6, 9, 200, 11);
  const VelocityCorrelation& ensemble = seeds.ensemble;
  EXPECT_EQ(ensemble.series(), (std::vector<std::size_t>{6, 9}));
  const CorrelationResult r = ensemble.result(3);
  EXPECT_EQ(r.blocks, 3u);
  EXPECT_EQ(r.frames, 15u);

  std::vector<double> means;
  const std::pair<int, int> blocks[] = {{0, 2}, {2, 4}, {4, 6}, {6, 9}, {9, 12}, {12, 15}};
  for (const auto& [begin, end] : blocks) {
    double sum = 0.0;
    for (int f = begin; f < end; ++f) sum += ensemble.temperatures()[static_cast<std::size_t>(f)];
    means.push_back(sum / (end - begin));
  }
  double total = 0.0;
  for (std::size_t f = 0; f < 15; ++f) total += ensemble.temperatures()[f];
  // Every frame lies in a block here, so the block ratio's centre is the mean over all frames.
  const double mean = total / 15.0;
  double sq = 0.0;
  for (double m : means) sq += (m - mean) * (m - mean);
  // The spread of the 6 block means.
  EXPECT_NEAR(r.temperature_error, std::sqrt(sq / 30.0), 1e-12 * std::sqrt(sq / 30.0));
  EXPECT_DOUBLE_EQ(r.temperature, mean);
  // The two seeds differ in T by a factor 2.25: the between-seed spread dominates the error,
  // far above the within-seed error of seed_a alone.
  EXPECT_GT(r.temperature_error, 2.0 * seeds.a.result(3).temperature_error);
}

// The same layout for the structure factor: S_perp in bin 1 has the spread of the 2 x 2 block
// ratios (sum of S over sum of wave vectors per block), each block inside one seed.
TEST(Append, StructureFactorErrorsComeFromBlocksWithinEachSeed) {
  StructureFactorConfig config;
  config.dk = 0.5;
  config.k_max = 2.0;
  config.method = StructureFactorMethod::direct;
  TwoSeeds<StructureFactor> seeds(config, 4, 5, 100, 5);
  StructureFactor& ensemble = seeds.ensemble;
  EXPECT_EQ(ensemble.series(), (std::vector<std::size_t>{4, 5}));
  EXPECT_EQ(ensemble.samples(), 9u);
  const StructureFactorResult r = ensemble.result(2);
  EXPECT_EQ(r.blocks, 2u);

  const std::size_t bin = 1;
  const auto& frames = ensemble.per_frame();
  std::vector<double> ratios;
  const std::pair<int, int> blocks[] = {{0, 2}, {2, 4}, {4, 6}, {6, 8}};  // frame 8 dropped
  for (const auto& [begin, end] : blocks) {
    double s = 0.0, n = 0.0;
    for (int f = begin; f < end; ++f) {
      s += frames[static_cast<std::size_t>(f)].perp[bin];
      n += frames[static_cast<std::size_t>(f)].wave_vectors[bin];
    }
    ratios.push_back(s / n);
  }
  double s_all = 0.0, n_all = 0.0, s_blocks = 0.0, n_blocks = 0.0;
  for (std::size_t f = 0; f < 9; ++f) {
    s_all += frames[f].perp[bin];
    n_all += frames[f].wave_vectors[bin];
    if (f < 8) {
      s_blocks += frames[f].perp[bin];
      n_blocks += frames[f].wave_vectors[bin];
    }
  }
  const double centre = s_blocks / n_blocks;
  double sq = 0.0;
  for (double x : ratios) sq += (x - centre) * (x - centre);
  // Same sums, different order: 1e-12 relative.
  EXPECT_NEAR(r.s_perp[bin].mean, s_all / n_all, 1e-12 * r.s_perp[bin].mean);
  EXPECT_NEAR(r.s_perp[bin].error, std::sqrt(sq / 12.0), 1e-12 * std::sqrt(sq / 12.0));
  EXPECT_THROW(ensemble.append(StructureFactor(StructureFactorConfig{.dk = 0.25})),
               std::invalid_argument);
}

TEST(Append, RefusesOtherBins) {
  VelocityCorrelationConfig a;
  a.r_max = 4.0;
  VelocityCorrelationConfig b = a;
  b.dr = 0.25;
  VelocityCorrelation corr(a);
  EXPECT_THROW(corr.append(VelocityCorrelation(b)), std::invalid_argument);
  FlowField field(FlowFieldConfig{.extent = 3.0, .bin = 1.0});
  EXPECT_THROW(field.append(FlowField(FlowFieldConfig{.extent = 4.0, .bin = 1.0})),
               std::invalid_argument);
}

}  // namespace
}  // namespace gran::analysis
