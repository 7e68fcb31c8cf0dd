#pragma once
// When has a driven gas reached its steady state? From the per-frame temperature series:
//  1. The second half of the series is the reference. It is cut into 10 blocks; the spread of
//     their means gives the noise of one block mean, sigma_b (block averaging keeps correlated
//     frames from being over-trusted). If the two halves of the reference differ by more than
//     z combined standard errors, the series is still drifting: not steady.
//  2. Otherwise the whole series is cut into blocks of the same length from frame 0, and the
//     steady state starts at the first block from which every block mean lies within
//     z sigma_b sqrt(1 + 1/10) of the reference mean.
// The first steady frame s is reported so that the user can discard frames [0, s) (e.g.
// `--frames s:` in gran-analyze, or a longer --equilibrate) before recording.

#include <cstddef>
#include <span>
#include <vector>

namespace gran::sim {

struct SteadyState {
  bool steady = false;          ///< a start passing the drift test was found
  std::size_t first_frame = 0;  ///< first steady frame s (meaningful if steady)
  double mean = 0.0;   ///< mean over [s, n) (over the second half if not steady), 10 blocks
  double error = 0.0;  ///< its standard error from those block averages
};

/// Freud-style compute object: accumulate() one value per frame, result() when needed.
class SteadyStateDetector {
 public:
  /// z: threshold in standard errors, > 0. The default 4 makes a false alarm for one block of
  /// a steady Gaussian series ~6e-5, small enough over a scan of ~10 blocks even with the
  /// ~20 % uncertainty of sigma_b from 10 blocks.
  explicit SteadyStateDetector(double z = 4.0);

  void accumulate(double value) { series_.push_back(value); }
  void reset() { series_.clear(); }
  [[nodiscard]] std::size_t size() const { return series_.size(); }

  /// Needs at least 20 values (a reference of 10 blocks of at least one frame); with fewer,
  /// steady = false.
  [[nodiscard]] SteadyState result() const;

 private:
  double z_;
  std::vector<double> series_;
};

/// Mean and standard error of `values` from `blocks` contiguous block means (a tail shorter
/// than a block is dropped). values.size() >= blocks >= 2.
struct BlockMean {
  double mean;
  double error;
};
BlockMean block_mean(std::span<const double> values, std::size_t blocks);

}  // namespace gran::sim
