#pragma once
// Transverse and longitudinal current correlations and the shear viscosity from their decay.
//
// The momentum density of one frame at a wave vector k of the periodic box,
//   j(k) = sum_i u_i exp(i k . r_i),   k = 2 pi (nx / Lx, ny / Ly),
// with u_i the velocity relative to the frame's mean (lab frame if asked), splits into its
// longitudinal part j_par = j . k/|k| and its transverse part j_perp = j . p, p = k/|k| turned
// by +90 degrees. The time correlations
//   C_a(k, t) = < Re j_a(k, t0 + t) conj(j_a(k, t0)) > / N,      a = par, perp,
// are averaged over time origins t0 and over the wave vectors of one shell (equal |k|). In a
// fluid, linearised hydrodynamics gives C_perp(k, t) = C_perp(k, 0) exp(-nu k^2 t) with nu the
// kinematic shear viscosity; CurrentCorrelation fits that per shell (viscosity_fit.hpp).
//
// Wave vectors: only the half plane ny > 0 or (ny = 0, nx > 0) is used, since j(-k) is the
// conjugate of j(k) and gives the same C; each vector counted here is an independent one. They
// are the smallest of the box ordered by |k|, whole shells: the shells of the `wave_vectors`
// smallest, the last shell completed, or (k_max given) every one with |k| <= k_max.
//
// A sample is one frame's j_par and j_perp at every wave vector, with its time; the products
// over lags are formed in result(), so append() of another seed's samples works and no pair of
// frames straddles two seeds. Lags are whole frame intervals: the frames of each series must
// be equally spaced in time (to 1e-6 relative) with one interval for all series.
//
// Time origins: in a series of n frames and a largest lag of L intervals, the origins are the
// first n - L frames, so every lag averages over the same origins; the error bars come from
// `blocks` blocks of consecutive origins within each series (blocks_within). Cost: the sums
// are O(N x wave vectors) per frame; result() is O(origins x L x wave vectors).

#include <Eigen/Core>
#include <complex>
#include <cstddef>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "gran/analysis/block_average.hpp"
#include "gran/analysis/compute.hpp"
#include "gran/analysis/viscosity_fit.hpp"
#include "gran/formats/frame.hpp"

namespace gran::analysis {

struct CurrentCorrelationConfig {
  /// The shells of this many smallest wave vectors (half plane), the last shell completed; in
  /// [1, max_wave_vectors]. Ignored when k_max is set.
  std::size_t wave_vectors = 20;
  std::optional<double> k_max;  ///< every wave vector with |k| <= k_max instead, 1/sigma
  std::optional<double>
      max_lag;  ///< largest lag, sigma/v0; unset: a quarter of the shortest series
  std::optional<double>
      fit_until;           ///< fit window end, sigma/v0; unset: automatic (viscosity_fit.hpp)
  bool lab_frame = false;  ///< false: velocities relative to the frame's mean velocity
};

/// Upper bound on the wave vectors of one analysis (each costs N operations a frame).
inline constexpr std::size_t max_wave_vectors = 5000;

/// One wave vector of the half plane.
struct WaveVector {
  int nx = 0, ny = 0;
  double kx = 0.0, ky = 0.0;  ///< 1/sigma
  double k = 0.0;             ///< |k|, 1/sigma
};

/// The wave vectors a configuration selects in `box`, ordered by |k| (then ny, nx), with the
/// index of the first vector of each shell and one past the last (shell_begin.back()).
struct WaveVectorShells {
  std::vector<WaveVector> vectors;
  std::vector<std::size_t> shell_begin;
  [[nodiscard]] std::size_t shells() const { return shell_begin.size() - 1; }
};

/// Throws std::invalid_argument naming --wave-vectors or --kmax for a bad count, a k_max
/// below the smallest |k| of the box, or more than max_wave_vectors vectors.
WaveVectorShells current_wave_vectors(const Eigen::Vector2d& box,
                                      const CurrentCorrelationConfig& params);

/// One frame: j_par and j_perp at every wave vector (v0), and the frame's time.
struct CurrentSample {
  double time = 0.0;  ///< sigma/v0
  std::vector<std::complex<double>> par, perp;
  double temperature = 0.0;  ///< (1/2N) sum |v - V|^2, m v0^2
};

/// The sums j_par, j_perp of one frame in `box` over `vectors` (direct sums with exp(i k.r) built
/// by repeated multiplication per particle: O(N x (vectors + largest |n|))). Unless lab_frame,
/// velocities are relative to their mean and the phases to the centre of mass `centre`:
/// j(k) exp(-i k . centre), so that the correlations of two frames follow the drifting gas.
CurrentSample current_sample(const Eigen::Vector2d& box, std::span<const WaveVector> vectors,
                             std::span<const Eigen::Vector2d> position,
                             std::span<const Eigen::Vector2d> velocity, bool lab_frame,
                             const Eigen::Vector2d& centre);

/// The per-shell correlations over lags 0 .. lag_frames and the viscosity fit of each shell.
struct CurrentCorrelationResult {
  std::vector<double> k;             ///< shell |k|, 1/sigma
  std::vector<double> wave_vectors;  ///< independent wave vectors in the shell (k, -k once)
  std::vector<double> lag_time;      ///< l x interval, l = 0 .. lag_frames, sigma/v0
  /// [shell][lag]: C_perp, C_par (v0^2) and each divided by its value at lag 0 (ratio of block
  /// sums: per block the sum of the lag's products over the sum of the lag-0 products).
  std::vector<std::vector<MeanError>> c_perp, c_par, c_perp_norm, c_par_norm;
  std::vector<ViscosityFit> fit;  ///< per shell, from c_perp_norm
  std::vector<MeanError> nu;      ///< kinematic shear viscosity per shell, sigma v0
  std::vector<MeanError> eta;     ///< rho nu, rho = m N / (Lx Ly), m v0 / sigma
  double interval = 0.0;          ///< frame interval, sigma/v0
  std::size_t lag_frames = 0;     ///< largest lag in frame intervals
  std::size_t origins = 0;        ///< time origins over every series
  double density = 0.0;           ///< rho = N / (Lx Ly), m / sigma^2
  MeanError temperature;          ///< over every frame, blocks of frames, m v0^2
  std::size_t blocks = 0;         ///< blocks of origins per series behind the errors
  std::size_t frames = 0;
};

class CurrentCorrelation {
 public:
  using Sample = formats::Frame;

  /// Throws std::invalid_argument naming the option (--wave-vectors, --kmax, --max-lag,
  /// --fit-until) for a bad value.
  explicit CurrentCorrelation(const CurrentCorrelationConfig& params);

  /// Adds one frame (its time from frame.time), its phases following the centre of mass of
  /// its image counters unless lab_frame (file_centre_of_mass). Throws std::invalid_argument
  /// for a frame without velocities, of another box or particle count than the first, a bad
  /// box, or one file_centre_of_mass refuses.
  void accumulate(const formats::Frame& frame);
  /// The same on plain arrays: box edges and positions in sigma, velocities v0, time sigma/v0,
  /// and the centre of mass the phases follow, sigma (centre_of_mass.hpp; default: the origin,
  /// right only for a gas that does not drift; the Python binding refuses a drifting gas
  /// without it). Ignored with lab_frame.
  void accumulate(const Eigen::Vector2d& box, std::span<const Eigen::Vector2d> position,
                  std::span<const Eigen::Vector2d> velocity, double time,
                  const std::optional<Eigen::Vector2d>& centre = std::nullopt);
  /// Adds the samples of `other` (same box, wave vectors and N) as a further series, or to the
  /// last series (compute.hpp).
  void append(const CurrentCorrelation& other, Series how = Series::separate);
  /// The per-frame sums, times and temperatures, with the box and N (compute.hpp); restore()
  /// replaces every frame by those of `state`.
  [[nodiscard]] ComputeState state() const;
  void restore(const ComputeState& state);
  void reset();

  [[nodiscard]] const CurrentCorrelationConfig& params() const { return params_; }
  [[nodiscard]] std::size_t frames() const { return samples_.size(); }
  [[nodiscard]] std::size_t samples() const { return samples_.size(); }
  [[nodiscard]] const std::vector<std::size_t>& series() const { return series_; }
  [[nodiscard]] const std::vector<CurrentSample>& per_frame() const { return samples_; }
  /// The wave vectors (empty before the first frame).
  [[nodiscard]] const WaveVectorShells& wave_vectors() const { return shells_; }
  [[nodiscard]] std::size_t particles() const { return particles_; }
  [[nodiscard]] const Eigen::Vector2d& box() const { return box_; }

  /// The frame interval of the samples, sigma/v0. Throws std::invalid_argument ("time:
  /// expected equally spaced frames ...") unless every series is equally spaced to 1e-6
  /// relative with one interval, and without two frames.
  [[nodiscard]] double interval() const;
  /// The largest lag in frame intervals: llround(max_lag / interval), default a quarter of
  /// the shortest series. Throws std::invalid_argument naming --max-lag if it rounds to 0 or
  /// leaves a series without an origin.
  [[nodiscard]] std::size_t lag_frames() const;

  /// Correlations, fits and errors from `blocks` blocks of origins per series (clipped to the
  /// fewest origins of a series). Throws std::invalid_argument as interval() and lag_frames().
  [[nodiscard]] CurrentCorrelationResult result(std::size_t blocks) const;

 private:
  CurrentCorrelationConfig params_;
  WaveVectorShells shells_;
  Eigen::Vector2d box_ = Eigen::Vector2d::Zero();
  std::size_t particles_ = 0;
  std::vector<CurrentSample> samples_;
  std::vector<std::size_t> series_;
};

}  // namespace gran::analysis
