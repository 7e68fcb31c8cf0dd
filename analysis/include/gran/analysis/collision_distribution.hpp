#pragma once
// Distributions of collision velocities (paper Fig. 3) from the collision log: the relative
// speed v_c = |v1 - v2| and the normal approach speed u = (v1 - v2) . k at collision, both
// scaled by sqrt(T), as normalised histograms of x = v / sqrt(T) with block error bars (blocks
// of consecutive collisions, i.e. blocks in time), the elastic molecular-chaos curves
// (docs/physics.md), the moments <v_c^2>/T (elastic 6) and <u^2>/T (elastic 4), and the Hellinger
// distance between each histogram and its elastic curve.
//
// Hellinger distance H = sqrt(1 - sum_b sqrt(p_b q_b)), with p_b the fraction of logged
// collisions in bin b and q_b the elastic probability of the same bin (the integral of the
// curve over it); the collisions beyond the last bin and the elastic tail beyond it form one
// more bin. H is 0 for identical distributions and 1 for disjoint ones; a sample of n
// collisions drawn from the elastic curve itself gives H of order sqrt(bins / (8 n)).

#include <cstddef>
#include <span>
#include <vector>

#include "gran/analysis/block_average.hpp"
#include "gran/analysis/compute.hpp"
#include "gran/formats/frame.hpp"

namespace gran::analysis {

/// Elastic molecular chaos, x = v_c / sqrt(T): P(x) = x^2 exp(-x^2/4) / (2 sqrt(pi)).
double elastic_relative_speed_density(double x);
/// Its cumulative distribution: erf(x/2) - x exp(-x^2/4) / sqrt(pi).
double elastic_relative_speed_cdf(double x);
/// Elastic molecular chaos, x = u / sqrt(T): P(x) = (x/2) exp(-x^2/4).
double elastic_approach_speed_density(double x);
/// Its cumulative distribution: 1 - exp(-x^2/4).
double elastic_approach_speed_cdf(double x);

struct CollisionDistributionConfig {
  double temperature = 0.0;  ///< T of the same time window, m v0^2; > 0
  double bin_width = 0.1;    ///< histogram bin width in x = v / sqrt(T), dimensionless; > 0
  double x_max = 8.0;        ///< upper edge of the last bin in x; > bin_width
};

class CollisionDistribution {
 public:
  using Sample = std::span<const formats::CollisionRecord>;

  /// Throws std::invalid_argument naming the parameter.
  explicit CollisionDistribution(const CollisionDistributionConfig& params);

  /// Adds one block of consecutive collisions (one time block for the error bars: a sample in
  /// the sense of compute.hpp is a block).
  void accumulate(std::span<const formats::CollisionRecord> block);
  void reset();
  /// Adds the blocks of `other` (same bins; its own temperature scaled them) as a further
  /// series, or to the last series (compute.hpp). Throws std::invalid_argument if the bins
  /// differ.
  void append(const CollisionDistribution& other, Series how = Series::separate);
  /// The per-block histograms and sums (compute.hpp); restore() replaces every block by those
  /// of `state` (of a distribution with the same bins).
  [[nodiscard]] ComputeState state() const;
  void restore(const ComputeState& state);
  [[nodiscard]] std::size_t samples() const { return blocks_.size(); }
  /// Blocks per series, in order (one series unless append() was called).
  [[nodiscard]] const std::vector<std::size_t>& series() const { return series_; }

  struct Histogram {
    std::vector<double> density;  ///< probability density in x per bin, 1
    std::vector<double> error;    ///< standard error from the spread of the blocks; NaN if < 2
    std::vector<double>
        elastic;  ///< elastic curve averaged over each bin (bin probability / width)
    double overflow_fraction = 0.0;  ///< fraction of collisions with x >= x_max
    double hellinger = 0.0;          ///< distance from the elastic curve (see above)
  };

  [[nodiscard]] const CollisionDistributionConfig& params() const { return params_; }
  [[nodiscard]] std::size_t bins() const { return bins_; }
  [[nodiscard]] double bin_lower(std::size_t bin) const;
  [[nodiscard]] double bin_upper(std::size_t bin) const;
  [[nodiscard]] std::size_t collisions() const { return collisions_; }
  [[nodiscard]] std::size_t blocks() const { return blocks_.size(); }

  [[nodiscard]] Histogram relative_speed() const;
  [[nodiscard]] Histogram approach_speed() const;
  /// <v_c^2>/T over all collisions, error from the blocks (elastic value 6).
  [[nodiscard]] MeanError mean_square_relative_speed() const;
  /// <u^2>/T (elastic value 4).
  [[nodiscard]] MeanError mean_square_approach_speed() const;
  /// <v_c>/sqrt(T) (elastic 4/sqrt(pi)).
  [[nodiscard]] MeanError mean_relative_speed() const;

  /// Everything above at once.
  struct Result {
    Histogram relative_speed, approach_speed;
    MeanError mean_square_relative_speed, mean_square_approach_speed, mean_relative_speed;
  };
  [[nodiscard]] Result result() const;

 private:
  struct Block {
    std::vector<double> vc_counts, u_counts;  // per bin, plus one overflow bin at the end
    double n = 0, vc2 = 0, u2 = 0, vc = 0;
  };
  [[nodiscard]] Histogram histogram(std::vector<double> Block::*counts,
                                    double (*cdf)(double)) const;
  [[nodiscard]] MeanError block_mean(double Block::*sum) const;

  CollisionDistributionConfig params_;
  std::size_t bins_ = 0;
  std::size_t collisions_ = 0;
  std::vector<Block> blocks_;
  std::vector<std::size_t> series_;
};

}  // namespace gran::analysis
