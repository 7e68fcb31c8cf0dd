#include "gran/sim/steady_state.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace gran::sim {

BlockMean block_mean(std::span<const double> values, std::size_t blocks) {
  if (blocks < 2 || values.size() < blocks) {
    throw std::invalid_argument("block mean: " + std::to_string(values.size()) +
                                " values cannot fill " + std::to_string(blocks) + " blocks");
  }
  const std::size_t length = values.size() / blocks;
  std::vector<double> means(blocks, 0.0);
  double total = 0.0;
  for (std::size_t b = 0; b < blocks; ++b) {
    for (std::size_t k = b * length; k < (b + 1) * length; ++k) means[b] += values[k];
    means[b] /= static_cast<double>(length);
    total += means[b];
  }
  const double mean = total / static_cast<double>(blocks);
  double spread = 0.0;
  for (double m : means) spread += (m - mean) * (m - mean);
  const auto count = static_cast<double>(blocks);
  return {mean, std::sqrt(spread / (count * (count - 1.0)))};
}

SteadyStateDetector::SteadyStateDetector(double z) : z_(z) {
  if (!(z > 0.0)) {
    throw std::invalid_argument("steady-state detector: z must be positive, found " +
                                std::to_string(z));
  }
}

SteadyState SteadyStateDetector::result() const {
  constexpr std::size_t blocks = 10;
  SteadyState state;
  const std::size_t n = series_.size();
  if (n < 2 * blocks) return state;
  const std::span<const double> all(series_);
  const std::span<const double> reference = all.subspan(n / 2);
  const BlockMean tail = block_mean(reference, blocks);
  state.mean = tail.mean;
  state.error = tail.error;

  const std::size_t half = reference.size() / 2;
  const BlockMean first = block_mean(reference.first(half), blocks / 2);
  const BlockMean second = block_mean(reference.subspan(half), blocks / 2);
  if (std::abs(first.mean - second.mean) > z_ * std::hypot(first.error, second.error)) {
    return state;  // still drifting
  }

  const std::size_t length = reference.size() / blocks;
  const double sigma_block = tail.error * std::sqrt(static_cast<double>(blocks));
  const double band = z_ * sigma_block * std::sqrt(1.0 + 1.0 / static_cast<double>(blocks));
  // Walk back from the reference: the steady state starts after the last block outside.
  std::size_t start = n / 2;
  while (start >= length) {
    const std::span<const double> block = all.subspan(start - length, length);
    double sum = 0.0;
    for (double x : block) sum += x;
    if (std::abs(sum / static_cast<double>(length) - tail.mean) > band) break;
    start -= length;
  }
  if (start < length) start = 0;  // the partial first block is as good as the one after it
  const BlockMean steady = block_mean(all.subspan(start), blocks);
  return {true, start, steady.mean, steady.error};
}

}  // namespace gran::sim
