#include "gran/analysis/block_average.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace gran::analysis {
namespace {

void check_blocks(std::size_t samples, std::size_t blocks) {
  if (blocks < 1) throw std::invalid_argument("block average: need at least one block");
  if (samples < blocks) {
    throw std::invalid_argument("block average: " + std::to_string(samples) +
                                " samples cannot fill " + std::to_string(blocks) + " blocks");
  }
}

MeanError mean_and_error(const std::vector<double>& block_values, double mean) {
  MeanError result{mean, std::numeric_limits<double>::quiet_NaN(), block_values.size()};
  const std::size_t m = block_values.size();
  if (m < 2) return result;
  double sum_sq = 0.0;
  for (double v : block_values) sum_sq += (v - mean) * (v - mean);
  result.error = std::sqrt(sum_sq / static_cast<double>(m * (m - 1)));
  return result;
}

}  // namespace

MeanError block_average(std::span<const double> values, std::size_t blocks) {
  const std::size_t ones = values.size();
  return block_ratio(values, std::vector<double>(ones, 1.0), blocks);
}

std::vector<BlockRange> blocks_within(std::span<const std::size_t> series_lengths,
                                      std::size_t blocks) {
  std::vector<BlockRange> ranges;
  std::size_t offset = 0;
  for (std::size_t samples : series_lengths) {
    check_blocks(samples, blocks);
    const std::size_t length = samples / blocks;
    for (std::size_t b = 0; b < blocks; ++b) {
      ranges.push_back({offset + b * length, offset + (b + 1) * length});
    }
    offset += samples;
  }
  return ranges;
}

MeanError block_ratio(std::span<const double> numerator, std::span<const double> denominator,
                      std::size_t blocks) {
  const std::size_t samples = numerator.size();
  return block_ratio(numerator, denominator, blocks_within({&samples, 1}, blocks));
}

MeanError block_ratio(std::span<const double> numerator, std::span<const double> denominator,
                      std::span<const BlockRange> blocks) {
  if (numerator.size() != denominator.size()) {
    throw std::invalid_argument("block ratio: numerator and denominator differ in length");
  }
  std::vector<double> ratios;
  double total_num = 0.0;
  double total_den = 0.0;
  for (const BlockRange& block : blocks) {
    double num = 0.0;
    double den = 0.0;
    for (std::size_t k = block.begin; k < block.end; ++k) {
      num += numerator[k];
      den += denominator[k];
    }
    ratios.push_back(num / den);
    total_num += num;
    total_den += den;
  }
  return mean_and_error(ratios, total_num / total_den);
}

bool block_error_converged(double error, std::size_t length, double base_error,
                           std::size_t base_length, std::size_t samples) {
  if (!std::isfinite(error) || !std::isfinite(base_error) || base_length == 0) return false;
  if (error == 0.0 && base_error == 0.0) return true;
  if (!(base_error > 0.0) || length < base_length) return false;
  const double b = static_cast<double>(length) / static_cast<double>(base_length);
  const double n = static_cast<double>(samples) / static_cast<double>(base_length);
  const double ratio_squared = (error / base_error) * (error / base_error);
  return b * b * b > 2.0 * n * ratio_squared * ratio_squared;
}

std::vector<MeanError> block_average_bins(const std::vector<std::vector<double>>& per_frame,
                                          std::size_t blocks) {
  check_blocks(per_frame.size(), blocks);
  const std::size_t bins = per_frame.front().size();
  const std::size_t length = per_frame.size() / blocks;
  std::vector<MeanError> result(bins);
  std::vector<double> block_means;
  for (std::size_t bin = 0; bin < bins; ++bin) {
    block_means.clear();
    double total = 0.0;
    for (std::size_t b = 0; b < blocks; ++b) {
      double sum = 0.0;
      for (std::size_t k = b * length; k < (b + 1) * length; ++k) sum += per_frame[k][bin];
      block_means.push_back(sum / static_cast<double>(length));
      total += block_means.back();
    }
    result[bin] = mean_and_error(block_means, total / static_cast<double>(blocks));
  }
  return result;
}

std::string blocks_note(std::size_t asked, std::size_t used) {
  if (asked <= used) return {};
  return "  note: --blocks " + std::to_string(asked) + " is more than the frames hold; " +
         std::to_string(used) + " block(s) of one frame or more were used\n";
}

}  // namespace gran::analysis
