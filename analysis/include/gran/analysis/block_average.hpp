#pragma once
// Mean and standard error of a correlated time series by block averaging (Flyvbjerg &
// Petersen 1989): the series is cut into `blocks` contiguous blocks whose means are treated as
// independent samples. Every analysis that reports an error bar over frames uses this.

#include <cstddef>
#include <span>
#include <vector>

namespace gran::analysis {

struct MeanError {
  double mean = 0.0;
  double error = 0.0;  ///< standard error of the mean; NaN if fewer than two blocks
  std::size_t blocks = 0;
};

/// Plain block average of `values` with `blocks` equal blocks (a tail of fewer than one block
/// length is dropped). Throws std::invalid_argument if values.size() < blocks or blocks < 1.
MeanError block_average(std::span<const double> values, std::size_t blocks);

/// Ratio estimator sum(numerator) / sum(denominator) over blocks, e.g. a time-weighted mean
/// (numerator = integral over each interval, denominator = its duration). The error comes from
/// the spread of the per-block ratios. Same preconditions as block_average.
MeanError block_ratio(std::span<const double> numerator, std::span<const double> denominator,
                      std::size_t blocks);

/// Per-bin block average of a frame-by-bin array: `per_frame[f][b]`. Returns mean and error per
/// bin; bins are averaged the same way as block_average. A bin with a non-finite value in any
/// frame gives NaN.
std::vector<MeanError> block_average_bins(const std::vector<std::vector<double>>& per_frame,
                                          std::size_t blocks);

}  // namespace gran::analysis
