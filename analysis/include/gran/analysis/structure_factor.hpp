#pragma once
// Longitudinal and transverse velocity structure factors
//   S_a(k) = (1/N) < |sum_j v_j^a exp(i k . r_j)|^2 >,   a = par: v . k/|k|,  a = perp: v . p,
// p = k/|k| rotated by +90 degrees, for the wave vectors of the periodic box,
// k = 2 pi (nx / Lx, ny / Ly) with integer nx, ny, k != 0. Results are binned in |k|: bin b
// holds the wave vectors with b dk <= |k| < (b+1) dk, b = 0 .. ceil(k_max/dk) - 1, the last bin
// clipped at k_max (exclusive); a wave vector within 1e-9 relative of an edge counts as on it
// (the default dk = 2 pi / L puts every integer |n| on an edge). Per frame and bin the sums
// over the bin's wave vectors and their number are kept, so a driver can form block averages
// over frames; each frame's temperature is kept beside them so S / T can be averaged frame by
// frame (as corr does).
//
// k and -k give the same |.|^2 (the velocities are real). Only the half plane ny > 0, or
// ny = 0 and nx > 0, is computed, and each of its wave vectors enters both the sum and the
// count of its bin twice, for itself and for -k: `wave_vectors` counts k and -k separately.
//
// Two methods compute the Fourier sums F_x(k), F_y(k) of the two momentum components, which
// are then projected onto k (par) and across it (perp):
//  - direct: the sums as written, O(N x wave vectors); exact.
//  - gridded: each velocity component is spread onto an oversampled periodic grid with a
//    separable "exponential of semicircle" window phi(z) = exp(beta (sqrt(1 - z^2) - 1)),
//    |z| <= 1, of `window_width` grid points per axis; one real FFT per component; each mode
//    is divided by the window's Fourier transform (computed by quadrature of the truncated
//    window, so the only error left is aliasing of modes beyond the grid). The grid has
//    M >= oversampling x 2 nmax points per axis, nmax = k_max L / 2 pi, rounded up to a size
//    with prime factors 2, 3, 5, 7 only. O(N window_width^2 + M^2 log M). With the defaults
//    (oversampling 2, width 6) it agrees with the direct sum within 1e-3 relative in every
//    bin up to k = 2 pi (tests/analysis/test_structure_factor.cpp).
//  - automatic: direct when N x (half-plane wave vectors) <= direct_up_to, gridded otherwise.

#include <Eigen/Core>
#include <cstddef>
#include <functional>
#include <memory>
#include <numbers>
#include <span>
#include <string>
#include <vector>

#include "gran/analysis/block_average.hpp"
#include "gran/analysis/compute.hpp"
#include "gran/formats/frame.hpp"

namespace gran::analysis {

enum class StructureFactorMethod { automatic, direct, gridded };

/// "auto" | "direct" | "gridded"; throws std::invalid_argument naming --method otherwise.
StructureFactorMethod parse_structure_factor_method(const std::string& text);
std::string to_string(StructureFactorMethod method);

struct StructureFactorConfig {
  double dk = 0.0;                        ///< bin width, 1/sigma; > 0 (default_dk(box))
  double k_max = 2.0 * std::numbers::pi;  ///< exclusive upper edge of the last bin, 1/sigma
  StructureFactorMethod method = StructureFactorMethod::automatic;
  bool lab_frame = false;  ///< false: velocities relative to the frame's mean velocity
  /// gridded: grid points per axis over twice the largest |n| needed; in [1.5, 4].
  double oversampling = 2.0;
  /// gridded: window support in grid points per axis; in [4, 12].
  int window_width = 6;
  /// automatic: largest N x (half-plane wave vectors) computed by the direct sum.
  double direct_up_to = 4e7;
};

/// Default bin width for a box: 2 pi / min(Lx, Ly), 1/sigma.
double default_dk(const Eigen::Vector2d& box);

/// One frame's sums per bin (k and -k both counted, see above).
struct StructureSums {
  std::vector<double> par;           ///< sum over the bin's wave vectors of S_par, v0^2
  std::vector<double> perp;          ///< likewise S_perp, v0^2
  std::vector<double> wave_vectors;  ///< number of wave vectors (real to share the arithmetic)
  std::vector<double> k_sum;         ///< sum of their |k|, 1/sigma

  explicit StructureSums(std::size_t bins = 0)
      : par(bins), perp(bins), wave_vectors(bins), k_sum(bins) {}
  [[nodiscard]] std::size_t bins() const { return wave_vectors.size(); }
};

/// Called within a long per-frame sum with (particles summed, particles in the frame).
using ParticleProgress = std::function<void(std::size_t, std::size_t)>;

/// Number of bins for a bin width dk and edge k_max (both 1/sigma, positive).
std::size_t structure_bins(double dk, double k_max);

/// The direct sum over every wave vector with |k| < k_max, into structure_bins(dk, k_max)
/// bins. `velocity` is used as given (subtract the mean first if wanted); positions in sigma,
/// any periodic image. Throws std::invalid_argument for mismatched lengths or a bad box.
/// `report`, if given, is called with the particles summed so far and their number, now and
/// then: one frame's sum over many wave vectors can take minutes.
StructureSums structure_sums_direct(const Eigen::Vector2d& box,
                                    std::span<const Eigen::Vector2d> position,
                                    std::span<const Eigen::Vector2d> velocity, double dk,
                                    double k_max, const ParticleProgress& report = {});

/// The gridded method as an object that keeps its grids, FFTW plans and window transforms
/// between calls with the same grid (what StructureFactor uses frame after frame).
class GriddedStructure {
 public:
  /// Throws std::invalid_argument unless oversampling is in [1.5, 4] and the width in [4, 12].
  GriddedStructure(double oversampling, int window_width);
  GriddedStructure(GriddedStructure&&) noexcept;
  GriddedStructure& operator=(GriddedStructure&&) noexcept;
  ~GriddedStructure();

  /// As structure_sums_direct, by the gridded method.
  StructureSums compute(const Eigen::Vector2d& box, std::span<const Eigen::Vector2d> position,
                        std::span<const Eigen::Vector2d> velocity, double dk, double k_max);

  /// Grid points per axis of the last call (0 before any).
  [[nodiscard]] Eigen::Vector2i grid_size() const;

 private:
  double oversampling_;
  int window_width_;
  struct Workspace;
  std::unique_ptr<Workspace> workspace_;
};

/// One frame's structure factors from plain arrays (the Python API's entry point): velocities
/// relative to their mean unless params.lab_frame, params.dk = 0 replaced by default_dk(box).
StructureSums structure_sums(const Eigen::Vector2d& box, std::span<const Eigen::Vector2d> position,
                             std::span<const Eigen::Vector2d> velocity,
                             const StructureFactorConfig& params);

/// Per-bin averages over the accumulated frames, with block errors.
struct StructureFactorResult {
  std::vector<double> k;             ///< mean |k| of the bin's wave vectors (NaN if none), 1/sigma
  std::vector<double> k_lower;       ///< 1/sigma, inclusive
  std::vector<double> k_upper;       ///< 1/sigma, exclusive
  std::vector<double> wave_vectors;  ///< mean number per frame (k and -k both counted)
  std::vector<MeanError> s_par, s_perp;                ///< v0^2
  std::vector<MeanError> s_par_over_T, s_perp_over_T;  ///< 1, each frame divided by its T
  MeanError temperature;   ///< mean over every frame, error from the same blocks, m v0^2
  std::size_t blocks = 0;  ///< blocks per series behind the errors
  std::size_t frames = 0;
};

/// `r` without the bins that hold no wave vector of the box (k and every value NaN there): the
/// bins the result file and the Python module give. With the default dk the first bin,
/// [0, 2 pi / L), is one (k = 0 is excluded); a dk below 2 pi / L leaves more.
[[nodiscard]] StructureFactorResult without_empty_bins(const StructureFactorResult& r);

class StructureFactor {
 public:
  using Sample = formats::Frame;

  /// Throws std::invalid_argument naming the parameter (--dk, --kmax, oversampling, window
  /// width, direct_up_to) for a bad value.
  explicit StructureFactor(const StructureFactorConfig& params);

  /// Adds one frame. Throws std::invalid_argument if the frame has no velocities or velocities
  /// of the wrong length, no particles, or a non-positive box.
  void accumulate(const formats::Frame& frame);
  /// The same on plain arrays (sigma, v0).
  void accumulate(const Eigen::Vector2d& box, std::span<const Eigen::Vector2d> position,
                  std::span<const Eigen::Vector2d> velocity);
  /// Adds the frames of `other` (same bins) as a further series (blocks never straddle two
  /// series), or to the last series (compute.hpp). Throws std::invalid_argument if the bins
  /// differ.
  void append(const StructureFactor& other, Series how = Series::separate);
  /// The per-frame sums and temperatures (compute.hpp); restore() replaces every frame by
  /// those of `state` (of an object with the same parameters).
  [[nodiscard]] ComputeState state() const;
  void restore(const ComputeState& state);
  void reset();
  /// Reports the progress of each frame's direct sum (structure_sums_direct).
  void report_particles(ParticleProgress report) { report_ = std::move(report); }

  [[nodiscard]] const StructureFactorConfig& params() const { return params_; }
  [[nodiscard]] std::size_t bins() const { return bins_; }
  [[nodiscard]] double bin_lower(std::size_t bin) const;  ///< 1/sigma
  [[nodiscard]] double bin_upper(std::size_t bin) const;  ///< 1/sigma
  [[nodiscard]] std::size_t frames() const { return per_frame_.size(); }
  [[nodiscard]] std::size_t samples() const { return per_frame_.size(); }
  /// Frames per series, in order (one series unless append() was called).
  [[nodiscard]] const std::vector<std::size_t>& series() const { return series_; }

  /// Per-frame sums, in the order the frames were accumulated.
  [[nodiscard]] const std::vector<StructureSums>& per_frame() const { return per_frame_; }
  /// Per-frame temperature (1/2N) sum |v - V|^2, mean velocity V subtracted, m v0^2.
  [[nodiscard]] const std::vector<double>& temperatures() const { return temperatures_; }

  /// Averages over all frames (sum of the frames' S sums over the sum of their wave-vector
  /// counts), errors from `blocks` blocks of consecutive frames within each series
  /// (blocks_within, block_ratio; NaN below two blocks in all or where a bin has no wave
  /// vector). blocks is clipped to the shortest series; throws std::invalid_argument without
  /// a frame.
  [[nodiscard]] StructureFactorResult result(std::size_t blocks) const;

  /// Method used for the last frame: "direct" or "gridded".
  [[nodiscard]] const std::string& method_used() const { return method_used_; }
  /// Grid points per axis of the last gridded frame (0, 0 if none ran).
  [[nodiscard]] Eigen::Vector2i grid_size() const;

 private:
  StructureFactorConfig params_;
  std::size_t bins_ = 0;
  std::vector<StructureSums> per_frame_;
  std::vector<double> temperatures_;
  std::vector<std::size_t> series_;
  std::string method_used_;
  Eigen::Vector2i grid_size_ = Eigen::Vector2i::Zero();  ///< of the last gridded frame
  GriddedStructure gridded_;
  ParticleProgress report_;
};

}  // namespace gran::analysis
