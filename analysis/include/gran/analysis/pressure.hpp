#pragma once
// Virial pressure, compressibility factor Z, the paper's G(nu) (eq. 4) and the collision
// frequency of a hard-disk gas, from the per-interval accumulators gran-sim writes under
// /observables (formats/observables.hpp). No collision log needed.
//
// Over a window of intervals with total duration t, area A = Lx Ly, n = N / A:
//   T       = sum interval_thermal_energy_integral / (N t)                  [m v0^2]
//   P       = n T + sum interval_sum_virial / (2 A t)                        [m v0^2 / sigma^2]
//   Z       = P / (n T)                                                      [1]
//   e_eff   = sum interval_sum_restitution_approach_speed / sum interval_sum_approach_speed
//   G       = (Z - 1) / (1 + e_eff)                                          [1]
//   G_u     = m sigma sum interval_sum_approach_speed / (4 A t n T)          [1], equal to G
//             when every collision's impulse is m (1 + e) u / 2 (a cross-check)
//   omega   = 2 sum interval_collisions / (N t)   collisions per particle    [v0 / sigma]
//   G_omega = sqrt(pi) sigma omega / (8 sqrt(T / m))   (Enskog)              [1]
// Error bars: each series of intervals (one run, or one per seed of an ensemble) is cut into
// `blocks` contiguous blocks; ratios use block_ratio, G and G_omega the spread of their
// per-block values (block_average), over the blocks of every series. Each error is then checked
// against the blocking criterion (block_error_converged): blocks shorter than a few correlation
// times give errors that are too small, which near the paper's largest boxes, where slow
// long-wavelength flows set the correlation time, they are for runs of the paper's length.
// With automatic blocks the estimator takes the most blocks per series that pass the check.

#include <Eigen/Core>
#include <cstddef>
#include <span>
#include <string>
#include <vector>

#include "gran/analysis/block_average.hpp"
#include "gran/analysis/compute.hpp"

namespace gran::analysis {

/// The interval_* observables of one frame: sums over the interval (t[k-1], t[k]] ending there.
struct IntervalSums {
  double duration = 0.0;                        ///< sigma / v0, > 0
  double collisions = 0.0;                      ///< number of binary collisions, >= 0
  double sum_approach_speed = 0.0;              ///< sum of u, v0
  double sum_restitution_approach_speed = 0.0;  ///< sum of e(u) u, v0
  double sum_virial = 0.0;                      ///< sum of sigma |dp|, m v0 sigma
  double thermal_energy_integral = 0.0;  ///< integral of sum m |v - V_cm|^2 / 2 dt, m v0^2 sigma/v0

  IntervalSums& operator+=(const IntervalSums& other);
};

/// What is fixed for a run.
struct PressureSystem {
  std::size_t particles = 0;      ///< N, >= 1
  Eigen::Vector2d box{0.0, 0.0};  ///< periodic box edges Lx, Ly, sigma, > 0
  double diameter = 1.0;          ///< sigma, > 0
  double mass = 1.0;              ///< m, > 0
};

/// One block's estimates (the values whose spread gives the error bars).
struct PressureBlock {
  std::size_t intervals = 0;
  double duration = 0.0;             ///< sigma / v0
  double temperature = 0.0;          ///< m v0^2
  double compressibility = 0.0;      ///< Z
  double restitution = 0.0;          ///< e_eff
  double g = 0.0;                    ///< G
  double collision_frequency = 0.0;  ///< v0 / sigma
};

/// One level of the blocking check: the errors of G and T from blocks of `length` intervals.
struct BlockingLevel {
  std::size_t length = 0;  ///< intervals per block
  std::size_t blocks = 0;  ///< blocks of that length in the window (each series' tail left out)
  double duration = 0.0;   ///< mean duration of a block, sigma / v0
  double g_error = 0.0;    ///< standard error of G from these blocks
  double temperature_error = 0.0;      ///< standard error of T, m v0^2
  bool g_converged = false;            ///< block_error_converged for G at this length
  bool temperature_converged = false;  ///< ... for T
};

struct PressureResult {
  std::size_t intervals = 0;          ///< intervals (frames) in the window, over every series
  std::size_t blocks_per_series = 0;  ///< blocks within each series behind the errors
  double duration = 0.0;              ///< t, sigma / v0
  double collisions = 0.0;            ///< collisions in the window
  MeanError temperature;              ///< T, m v0^2
  MeanError pressure;                 ///< P, m v0^2 / sigma^2 (force per length in 2D)
  MeanError compressibility;          ///< Z = P / (n T)
  MeanError restitution;              ///< e_eff, impulse-weighted
  MeanError g;                        ///< G = (Z - 1) / (1 + e_eff)
  MeanError g_approach;               ///< G_u, the cross-check
  MeanError collision_frequency;      ///< omega per particle, v0 / sigma
  MeanError g_frequency;              ///< G_omega
  std::vector<PressureBlock> blocks;  ///< in time order; a tail shorter than a block is left out
  /// The quantities ("T", "P", "Z", "e_eff", "G", "G_u", "omega", "G_omega") whose error from
  /// `blocks` blocks fails block_error_converged: blocks too short for the correlation time, so
  /// the error is an underestimate. Empty when every error bar has converged.
  std::vector<std::string> unconverged;
  /// G's and T's errors for blocks of 1, 2, 4, ... intervals within each series, while every
  /// series holds one and at least 2 fit in all.
  std::vector<BlockingLevel> blocking;
};

/// Compute object (compute.hpp): accumulate the intervals of a window, append the windows of
/// further seeds of the same system, read the result.
class PressureEstimator {
 public:
  using Sample = IntervalSums;

  /// `blocks` per series for the error bars, or automatic_blocks. Throws std::invalid_argument
  /// naming the offending parameter (particles, box, diameter, mass, blocks >= 2 or automatic).
  PressureEstimator(const PressureSystem& system, std::size_t blocks);

  /// --blocks auto: the most blocks per series whose errors all pass the blocking check
  /// (block_error_converged), the optimal blocking level of Lee et al. (2011).
  static constexpr std::size_t automatic_blocks = 0;

  /// Adds one interval to the last series. Throws std::invalid_argument for a non-positive
  /// duration or a negative or non-finite sum.
  void accumulate(const IntervalSums& interval);
  /// Adds the intervals of `other` (the same system: another seed) as a further series (blocks
  /// never straddle two series), or to the last series (compute.hpp). Throws
  /// std::invalid_argument if the systems differ.
  void append(const PressureEstimator& other, Series how = Series::separate);
  /// The intervals (compute.hpp); restore() replaces every interval by those of `state`.
  [[nodiscard]] ComputeState state() const;
  void restore(const ComputeState& state);

  /// Estimates over everything accumulated. Means use every interval; error bars come from the
  /// blocks within each series. Throws std::invalid_argument if a series has fewer intervals
  /// than blocks or the window holds no thermal energy or no collisions.
  [[nodiscard]] PressureResult result() const;

  void reset();
  [[nodiscard]] std::size_t intervals() const { return intervals_.size(); }
  [[nodiscard]] std::size_t samples() const { return intervals_.size(); }
  /// Intervals per series, in order (one series unless append() was called).
  [[nodiscard]] const std::vector<std::size_t>& series() const { return series_; }
  [[nodiscard]] const PressureSystem& system() const { return system_; }

 private:
  /// The result with `blocks` blocks per series.
  [[nodiscard]] PressureResult result(std::size_t blocks) const;
  /// Fills r.unconverged (checking the errors from `blocks`, the sums of the reported blocks
  /// of `length` intervals or more) and r.blocking.
  void check_convergence(const std::vector<IntervalSums>& blocks, std::size_t length,
                         PressureResult& r) const;

  PressureSystem system_;
  std::size_t blocks_;
  std::vector<IntervalSums> intervals_;
  std::vector<std::size_t> series_;
};

/// The paper's quantities as functions of window sums (one block, or the whole window).
struct PressureFormulas {
  PressureSystem system;
  [[nodiscard]] double area() const { return system.box.x() * system.box.y(); }
  [[nodiscard]] double temperature(const IntervalSums& s) const;
  [[nodiscard]] double pressure(const IntervalSums& s) const;
  [[nodiscard]] double compressibility(const IntervalSums& s) const;
  [[nodiscard]] double restitution(const IntervalSums& s) const;
  [[nodiscard]] double g(const IntervalSums& s) const;
  [[nodiscard]] double g_approach(const IntervalSums& s) const;
  [[nodiscard]] double collision_frequency(const IntervalSums& s) const;
  [[nodiscard]] double g_frequency(const IntervalSums& s) const;
};

/// Automatic transient detection on the temperature of a run.
struct TransientDetection {
  std::size_t first_interval = 0;  ///< index into the series of the first interval kept
  std::size_t candidates_tested = 0;
  double drift_statistic = 0.0;  ///< |first block - rest| in standard errors at the chosen start
  /// |slope| of a line through the 20 block means in units of its standard error, there
  double trend_statistic = 0.0;
};

/// Tests window starts at 0, 1/20, 2/20, ... 10/20 of the series of intervals (given as the
/// thermal energy integral and the duration of each interval). At each start the kept
/// intervals are cut into 20 blocks; the start is accepted when the first block's temperature
/// differs from the mean of the other 19 by at most `threshold` standard errors (the block
/// spread estimated from the mean squared successive difference of those 19, which a smooth
/// drift hardly inflates), and when the slope of a least-squares line through the 20 block
/// means differs from zero by at most `threshold` of its standard errors (from the same
/// spread), so that a slow rise over the whole window is not taken for a steady state.
/// Returns the first accepted start. Throws
/// std::invalid_argument if the series has fewer than 40 intervals, and std::runtime_error if no
/// start up to half the series is accepted (the run never reaches a steady state).
/// `trend_threshold` bounds the slope's statistic (infinity: the first-block test alone).
TransientDetection detect_transient(std::span<const double> thermal_energy_integral,
                                    std::span<const double> duration, double threshold = 4.0,
                                    double trend_threshold = 4.0);

}  // namespace gran::analysis
