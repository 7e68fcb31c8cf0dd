#pragma once
// Mean and standard error of a correlated time series by block averaging (Flyvbjerg &
// Petersen 1989): the series is cut into `blocks` contiguous blocks whose means are treated as
// independent samples. Every analysis that reports an error bar over frames uses this.

#include <cstddef>
#include <span>
#include <string>
#include <vector>

namespace gran::analysis {

struct MeanError {
  double mean = 0.0;
  double error = 0.0;  ///< standard error of the mean; NaN if fewer than two blocks
  std::size_t blocks = 0;
};

/// A block of consecutive samples, [begin, end) in a series.
struct BlockRange {
  std::size_t begin = 0;
  std::size_t end = 0;
};

/// The summary's note when --blocks asked for more blocks than the frames fill (each block is
/// at least one frame of every seed, so `used` of them were made), else "".
std::string blocks_note(std::size_t asked, std::size_t used);

/// `blocks` equal blocks of consecutive samples within each of several series laid end to end
/// (lengths `series_lengths`), a tail shorter than one block dropped in each. One series gives
/// the blocks block_average and block_ratio cut; several (one per seed of a state) give blocks
/// that never straddle two series, so the spread of all of them combines the scatter within
/// each series with the scatter between series. Throws std::invalid_argument if a series is
/// shorter than `blocks` or blocks < 1.
std::vector<BlockRange> blocks_within(std::span<const std::size_t> series_lengths,
                                      std::size_t blocks);

/// Plain block average of `values` with `blocks` equal blocks (a tail of fewer than one block
/// length is dropped). Throws std::invalid_argument if values.size() < blocks or blocks < 1.
MeanError block_average(std::span<const double> values, std::size_t blocks);

/// Ratio estimator sum(numerator) / sum(denominator) over blocks, e.g. a time-weighted mean
/// (numerator = integral over each interval, denominator = its duration). The error comes from
/// the spread of the per-block ratios. Same preconditions as block_average.
MeanError block_ratio(std::span<const double> numerator, std::span<const double> denominator,
                      std::size_t blocks);

/// block_ratio over the given blocks (from blocks_within).
MeanError block_ratio(std::span<const double> numerator, std::span<const double> denominator,
                      std::span<const BlockRange> blocks);

/// Whether a block-averaged standard error is free of the bias that correlations between
/// neighbouring blocks leave in it: `error` from blocks of `length` samples out of `samples`,
/// against `base_error` from blocks of `base_length` samples (the shortest blocks the quantity
/// allows, ideally single samples). The criterion for the optimal blocking level of Lee,
/// Conduit, Nemec, Lopez Rios & Drummond (Phys. Rev. E 83, 066706, 2011): B^3 > 2 n
/// (error / base_error)^4, with B = length / base_length and n = samples / base_length.
/// For blocks much longer than the correlation time tau (in units of base blocks),
/// (error / base_error)^2 = 2 tau, and the criterion reads 2 tau / B < 1 / sqrt(2 m) for
/// m = n / B blocks: a bound on the error's relative bias, taken as 2 tau / B, below the
/// error's own statistical uncertainty. The bound is conservative (for an exponential decay
/// the bias is nearer tau / (2 B)), so even uncorrelated samples fail while B^3 <= 2 n: with
/// 10 blocks, below 45 samples. A verdict near the boundary is itself noisy (the error
/// scatters by 1 / sqrt(2 (m - 1))). A quantity that does not fluctuate (both errors zero)
/// has converged; a non-finite error has not.
bool block_error_converged(double error, std::size_t length, double base_error,
                           std::size_t base_length, std::size_t samples);

/// Per-bin block average of a frame-by-bin array: `per_frame[f][b]`. Returns mean and error per
/// bin; bins are averaged the same way as block_average. A bin with a non-finite value in any
/// frame gives NaN.
std::vector<MeanError> block_average_bins(const std::vector<std::vector<double>>& per_frame,
                                          std::size_t blocks);

}  // namespace gran::analysis
