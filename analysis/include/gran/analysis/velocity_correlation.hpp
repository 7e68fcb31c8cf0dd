#pragma once
// Velocity correlation functions of the paper (eqs. 2-3, Fig. 1):
//   <v1par v2par>(r)   = sum over pairs in the bin of (v1 . k)(v2 . k) / N_r,
//   <v1perp v2perp>(r) = sum over pairs in the bin of (v1 . p)(v2 . p) / N_r,
// with k the unit vector from particle 1 to particle 2 (minimum image in the periodic box) and
// p = k rotated by 90 degrees. Bins are [b dr, (b+1) dr) for b = 0 .. ceil(r_max/dr) - 1, the
// last one clipped at r_max; pairs at r >= r_max are left out.
//
// A compute object (compute.hpp): the constructor validates the parameters, accumulate() adds
// one frame's sums of products and pair counts per bin (kept per frame), result() forms the
// averages with block-average error bars from them, append() adds another object's frames as a
// further series (an ensemble of seeds), reset() clears.
//
// Two methods, both exact in what they sum, differing in how a pair is placed:
//  - exact: every pair within r_max through cell lists, placed by its true separation;
//    O(N * neighbours(r_max)).
//  - fft: the particle density and both velocity components are assigned to a square grid of
//    spacing h (nearest grid point), the tensor C_ab(d) = sum_pairs v1a v2b and the pair count
//    per grid offset d come from FFT correlations (FFTW, real-to-complex), each offset is
//    projected onto its own direction and binned by |d|; the self pairs at d = 0 are removed.
//    A pair is therefore placed at its grid offset, off its true separation by less than
//    sqrt(2) h; this is the method's only approximation. O(M^2 log M), M = L / h.
//  - automatic: exact alone when r_max <= exact_up_to (10 sigma: below it the exact method is
//    cheaper than one FFT; both costs scale with N, so the crossover is a radius, set here by the
//    benchmark at nu = 0.5); otherwise exact for the bins below exact_below (where the grid's
//    error in distance and direction matters most and pairs are few), fft beyond.

#include <Eigen/Core>
#include <cstddef>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "gran/analysis/compute.hpp"
#include "gran/analysis/frame_view.hpp"

namespace gran::analysis {

enum class CorrelationMethod { automatic, exact, fft };

/// "auto" | "exact" | "fft"; throws std::invalid_argument naming --method otherwise.
CorrelationMethod parse_correlation_method(const std::string& text);
std::string to_string(CorrelationMethod method);

struct VelocityCorrelationConfig {
  double dr = 0.5;     ///< bin width, sigma; > 0
  double r_max = 0.0;  ///< outer edge of the last bin, sigma; > 0 and <= min(Lx, Ly) / 2
  CorrelationMethod method = CorrelationMethod::automatic;
  bool lab_frame = false;  ///< false: velocities relative to the frame's mean velocity
  /// FFT grid spacing, sigma; 0 picks default_grid_spacing(dr). The grid has M = L / h cells
  /// per axis rounded up to a size with small prime factors, so the spacing used is <= this.
  double grid_spacing = 0.0;
  /// automatic method: bins entirely below this radius (sigma) are computed exactly.
  double exact_below = 6.0;
  /// automatic method: r_max (sigma) up to which everything is computed exactly.
  double exact_up_to = 10.0;
};

/// Default FFT grid spacing for a bin width dr (sigma): dr / 2, at most 0.25 sigma. With it the
/// FFT and exact results agree within 1e-2 T at r >= 6 sigma (4-frame averages of a strongly
/// correlated field), the tolerance tests/analysis/test_corr_fft.cpp enforces (see there).
double default_grid_spacing(double dr);

/// One frame's sums per bin. Pair counts count unordered pairs {i, j}, i != j, once.
struct CorrelationSums {
  std::vector<double> par;    ///< sum of v1par v2par, v0^2
  std::vector<double> perp;   ///< sum of v1perp v2perp, v0^2
  std::vector<double> pairs;  ///< number of pairs (a real number only to share the arithmetic)

  explicit CorrelationSums(std::size_t bins = 0) : par(bins), perp(bins), pairs(bins) {}
  [[nodiscard]] std::size_t bins() const { return pairs.size(); }
};

/// Exact pair sums over all pairs with r < r_max, into `bins` bins of width dr. `velocity` is
/// what is correlated (already mean-subtracted or not); positions and box come from `frame`.
CorrelationSums correlation_sums_exact(const FrameView& frame,
                                       std::span<const Eigen::Vector2d> velocity, double dr,
                                       double r_max);

/// FFT sums for the bins whose lower edge is >= r_min (bins below are left zero), grid
/// spacing at most `grid_spacing`. Returns the grid spacing used per axis in `used_spacing`.
CorrelationSums correlation_sums_fft(const FrameView& frame,
                                     std::span<const Eigen::Vector2d> velocity, double dr,
                                     double r_max, double r_min, double grid_spacing,
                                     Eigen::Vector2d* used_spacing = nullptr);

/// The FFT method as an object that keeps its grid buffers and FFTW plans between calls with
/// the same grid size (what VelocityCorrelation uses frame after frame).
class FftCorrelator {
 public:
  FftCorrelator();
  FftCorrelator(FftCorrelator&&) noexcept;
  FftCorrelator& operator=(FftCorrelator&&) noexcept;
  ~FftCorrelator();

  /// As correlation_sums_fft.
  CorrelationSums compute(const FrameView& frame, std::span<const Eigen::Vector2d> velocity,
                          double dr, double r_max, double r_min, double grid_spacing,
                          Eigen::Vector2d* used_spacing = nullptr);

 private:
  struct Workspace;
  std::unique_ptr<Workspace> workspace_;
};

/// The averaged functions per bin (NaN where a bin has no pair), with block-average errors
/// (NaN below 2 blocks).
struct CorrelationResult {
  std::vector<double> r;                 ///< bin centre, sigma
  std::vector<double> r_lower;           ///< bin lower edge (inclusive), sigma
  std::vector<double> r_upper;           ///< bin upper edge (exclusive), sigma
  std::vector<double> pairs;             ///< mean number of pairs per frame in the bin
  std::vector<double> par, par_error;    ///< <v1par v2par>, v0^2
  std::vector<double> perp, perp_error;  ///< <v1perp v2perp>, v0^2
  /// The same with each frame's products divided by that frame's temperature, 1.
  std::vector<double> par_over_t, par_over_t_error;
  std::vector<double> perp_over_t, perp_over_t_error;
  double temperature = 0.0;  ///< mean over frames of the frame temperature, m v0^2
  double temperature_error = 0.0;
  std::size_t frames = 0;  ///< frames accumulated
  std::size_t blocks = 0;  ///< blocks per series behind the errors
};

class VelocityCorrelation {
 public:
  using Sample = FrameView;

  /// Throws std::invalid_argument naming the option (--dr, --rmax) for a bad parameter.
  explicit VelocityCorrelation(const VelocityCorrelationConfig& params);

  /// Adds one frame. Throws std::invalid_argument if the frame has no velocities, has
  /// velocities of the wrong length, or if r_max > min(Lx, Ly) / 2.
  void accumulate(const FrameView& frame);
  void reset();
  /// Adds the frames of `other` (same parameters) as a further series (blocks never straddle
  /// two series), or to the last series (compute.hpp). Throws std::invalid_argument if the
  /// bins differ.
  void append(const VelocityCorrelation& other, Series how = Series::separate);
  /// The per-frame sums and temperatures (compute.hpp); restore() replaces every frame by
  /// those of `state` (of an object with the same parameters).
  [[nodiscard]] ComputeState state() const;
  void restore(const ComputeState& state);

  /// Averages over every frame; errors from min(blocks, frames per series) blocks of
  /// consecutive frames within each series (blocks_within). Throws std::logic_error before the
  /// first frame.
  [[nodiscard]] CorrelationResult result(std::size_t blocks) const;

  [[nodiscard]] const VelocityCorrelationConfig& params() const { return params_; }
  [[nodiscard]] std::size_t bins() const { return bins_; }
  [[nodiscard]] double bin_lower(std::size_t bin) const;  ///< sigma
  [[nodiscard]] double bin_upper(std::size_t bin) const;  ///< sigma
  [[nodiscard]] std::size_t frames() const { return per_frame_.size(); }
  [[nodiscard]] std::size_t samples() const { return per_frame_.size(); }
  /// Frames per series, in order (one series unless append() was called).
  [[nodiscard]] const std::vector<std::size_t>& series() const { return series_; }

  /// Per-frame sums, in the order the frames were accumulated.
  [[nodiscard]] const std::vector<CorrelationSums>& per_frame() const { return per_frame_; }
  /// Per-frame temperature (1/2N) sum |v - V|^2 with the frame's mean V subtracted, m v0^2.
  [[nodiscard]] const std::vector<double>& temperatures() const { return temperatures_; }

  /// Sums over all accumulated frames.
  [[nodiscard]] CorrelationSums totals() const;
  /// totals().par / totals().pairs per bin (NaN where no pair), v0^2; likewise perp.
  [[nodiscard]] std::vector<double> par() const;
  [[nodiscard]] std::vector<double> perp() const;

  /// Methods used for the last frame, e.g. "exact", "fft", "exact+fft".
  [[nodiscard]] const std::string& method_used() const { return method_used_; }
  /// FFT grid spacing used (sigma; 0 if no FFT ran).
  [[nodiscard]] double grid_spacing_used() const { return grid_spacing_used_; }

 private:
  VelocityCorrelationConfig params_;
  std::size_t bins_ = 0;
  std::vector<CorrelationSums> per_frame_;
  std::vector<double> temperatures_;
  std::vector<std::size_t> series_;
  std::string method_used_;
  double grid_spacing_used_ = 0.0;
  FftCorrelator fft_;
};

}  // namespace gran::analysis
