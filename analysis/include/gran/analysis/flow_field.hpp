#pragma once
// The average velocity field around a particle in its co-moving frame (paper eqs. 5-7, Figs.
// 4-5), with the Alder-Wainwright time lag.
//
// For every centre particle i (any particle whose velocity, relative to the frame mean by
// default, is non-zero) the displacement r_j(t') - r_i(t) of every other particle j
// (minimum image) and its velocity v_j(t') are rotated clockwise by the angle theta_i(t) of
// v_i(t), so that v_i(t) points along +x, and binned on a square grid of bins of side B centred
// on k B, k = -K..K, K = floor(R / B). t' = t gives the equal-time field of eq. 5; t' > t the
// lagged field of eq. 7. The particle itself is never binned: its own rotated velocity at t'
// is the "origin value" (|v_i| at zero lag), kept separately.
//
// Two normalisations of the binned sums S(b) = sum over centres and neighbours in bin b:
//  - eq. 6 (the paper): u(b) = S(b) / (number of centres), a momentum density per centre; its
//    origin value is the mean speed <|v_i|>. Plots, ratios and derived fields use this one.
//  - conditional mean: S(b) / (number of neighbours found in b), the mean velocity of a
//    neighbour at that place; undefined (NaN) where no neighbour was ever found.
//
// accumulate() keeps the sums of every call separately, so error bars can be made from block
// averages over origin frames (block_average.hpp).

#include <Eigen/Core>
#include <cstddef>
#include <vector>

#include "gran/analysis/block_average.hpp"
#include "gran/analysis/compute.hpp"
#include "gran/analysis/frame_view.hpp"

namespace gran::analysis {

struct FlowFieldConfig {
  double extent = 10.0;  ///< R: half-width of the grid to the outermost bin centre, sigma, > 0
  double bin = 1.0;      ///< B: side of a square bin, sigma, > 0 and <= R
  bool subtract_mean_velocity = true;  ///< velocities relative to each frame's mean velocity
  std::size_t threads = 1;  ///< worker threads per frame (the sums have the same bits for any)
};

/// Geometry of the square grid: side() x side() bins, bin (ix, iy) centred at
/// ((ix - K) B, (iy - K) B), stored row-major with ix fastest: index = iy * side() + ix.
struct FlowGrid {
  double bin = 1.0;   ///< B, sigma
  int half_bins = 0;  ///< K

  [[nodiscard]] int side() const { return 2 * half_bins + 1; }
  [[nodiscard]] std::size_t bins() const {
    return static_cast<std::size_t>(side()) * static_cast<std::size_t>(side());
  }
  /// Distance from the origin to the outer edge of the grid, (K + 1/2) B, sigma.
  [[nodiscard]] double half_width() const { return (half_bins + 0.5) * bin; }
  /// Bin-centre coordinate of grid column or row `i` (0 <= i < side()), sigma.
  [[nodiscard]] double centre(int i) const { return (i - half_bins) * bin; }
  [[nodiscard]] std::size_t origin_index() const {
    return static_cast<std::size_t>(half_bins) * static_cast<std::size_t>(side() + 1);
  }
};

/// The raw sums of one accumulate() call (one origin frame).
struct FlowFieldSums {
  std::vector<double> sum_x;  ///< per bin: sum of rotated neighbour velocities, x, v0
  std::vector<double> sum_y;  ///< per bin: same, y, v0
  std::vector<double> count;  ///< per bin: number of neighbours binned
  double centres = 0.0;       ///< particles used as centres
  double skipped = 0.0;       ///< particles without a direction (zero velocity), not centres
  double origin_x = 0.0;      ///< sum over centres of their own rotated velocity at t', x, v0
  double origin_y = 0.0;      ///< same, y, v0
  double density = 0.0;       ///< neighbour number density (N - 1) / (Lx Ly), sigma^-2
};

/// The averaged field on the grid (all per-bin vectors indexed as FlowGrid says).
struct FlowFieldResult {
  FlowGrid grid;
  std::size_t frames = 0;                 ///< accumulate() calls (origin frames)
  double centres = 0.0;                   ///< centres summed over frames
  double skipped = 0.0;                   ///< particles without a direction, summed over frames
  std::size_t error_blocks = 0;           ///< blocks of frames behind the error bars (NaN if < 2)
  std::vector<double> count;              ///< neighbours binned, summed over frames
  std::vector<double> pair_distribution;  ///< count / (centres B^2 n): g in the co-moving frame
  std::vector<double> u_x, u_y;           ///< eq. 6: S / centres, v0
  std::vector<double> u_x_error, u_y_error;
  std::vector<double> mean_x, mean_y;  ///< conditional mean S / count, v0 (NaN if empty)
  std::vector<double> mean_x_error, mean_y_error;
  MeanError origin;                ///< mean rotated own velocity at t', x: <|v_i|> at zero lag, v0
  MeanError origin_perpendicular;  ///< same, y (zero by symmetry), v0
  std::size_t longest_index = 0;   ///< bin of the longest off-origin u (eq. 6)
  double longest = 0.0;            ///< its length |u|, v0
  double longest_error = 0.0;
  double ratio = 0.0;  ///< longest / origin.mean (the paper's 0.2 / 0.27 / 0.008 / 0.008)
  double ratio_error = 0.0;
};

/// One sample of a flow field: the origin frame (time t) and the later frame (t' >= t; the
/// origin itself for the equal-time field).
struct LaggedFrames {
  FrameView origin;
  FrameView later;
  /// The centre of mass's displacement from origin to later, sigma (centre_of_mass.hpp): with
  /// velocities relative to the frames' mean, separations are taken in its frame. Zero for a
  /// lab-frame field or a gas that does not drift.
  Eigen::Vector2d displacement = Eigen::Vector2d::Zero();
};

class FlowField {
 public:
  using Sample = LaggedFrames;

  /// Throws std::invalid_argument naming --extent or --bin for non-positive or inconsistent
  /// values.
  explicit FlowField(const FlowFieldConfig& options);

  /// Adds the equal-time field of one frame (eq. 5). Throws std::invalid_argument if the frame
  /// has no velocities or the grid does not fit in the box (its half-diagonal must stay below
  /// half the shorter box edge, so no neighbour is seen twice).
  void accumulate(const FrameView& frame);

  /// Adds the lagged field (eq. 7): origins and rotations from `origin` (time t), neighbour
  /// positions and velocities from `later` (time t'), the separations less `displacement` (the
  /// centre of mass's from t to t', LaggedFrames). Both frames must have the same particles and
  /// box.
  void accumulate(const FrameView& origin, const FrameView& later,
                  const Eigen::Vector2d& displacement = Eigen::Vector2d::Zero());
  void accumulate(const LaggedFrames& frames) {
    accumulate(frames.origin, frames.later, frames.displacement);
  }

  void reset() {
    sums_.clear();
    series_.clear();
  }
  /// Adds the origin frames of `other` (same grid) as a further series, or to the last series
  /// (compute.hpp). Throws std::invalid_argument if the grids differ.
  void append(const FlowField& other, Series how = Series::separate);
  /// The per-origin sums (compute.hpp); restore() replaces every origin frame by those of
  /// `state` (of a field on the same grid). Both in flow_field_state.cpp.
  [[nodiscard]] ComputeState state() const;
  void restore(const ComputeState& state);
  /// Throws std::invalid_argument naming --extent if the grid does not fit in `box` (its
  /// half-diagonal must stay below half the shorter box edge, so no neighbour is seen twice).
  void check_box(const Eigen::Vector2d& box) const;

  [[nodiscard]] const FlowFieldConfig& options() const { return options_; }
  [[nodiscard]] const FlowGrid& grid() const { return grid_; }
  /// One entry per accumulate() call, in call order.
  [[nodiscard]] const std::vector<FlowFieldSums>& frame_sums() const { return sums_; }
  [[nodiscard]] std::size_t samples() const { return sums_.size(); }
  /// Origin frames per series, in order (one series unless append() was called).
  [[nodiscard]] const std::vector<std::size_t>& series() const { return series_; }
  /// The sums over every accumulate() call so far.
  [[nodiscard]] FlowFieldSums total() const;

  /// Averages over every accumulate() call so far; error bars from `error_blocks` blocks of
  /// consecutive calls within each series (fewer if a series has fewer calls). Throws
  /// std::logic_error before the first accumulate().
  [[nodiscard]] FlowFieldResult result(std::size_t error_blocks = 10) const;

 private:
  FlowFieldConfig options_;
  FlowGrid grid_;
  std::vector<FlowFieldSums> sums_;
  std::vector<std::size_t> series_;
};

}  // namespace gran::analysis
