#include "gran/analysis/current_correlation.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <tuple>

#include "fourier_sums.hpp"
#include "gran/analysis/centre_of_mass.hpp"
#include "number_text.hpp"

namespace gran::analysis {
namespace {

constexpr double nan = std::numeric_limits<double>::quiet_NaN();
constexpr double shell_tolerance = 1e-9;  ///< relative |k| difference within one shell
constexpr double spacing_tolerance = 1e-6;

void check_box(const Eigen::Vector2d& box) {
  if (!(box.x() > 0.0) || !(box.y() > 0.0) || !box.allFinite()) {
    throw std::invalid_argument("current correlation: expected a positive box, found " +
                                detail::number_text(box.x()) + " x " +
                                detail::number_text(box.y()));
  }
}

void check_count(std::size_t count) {
  if (count < 1 || count > max_wave_vectors) {
    throw std::invalid_argument("--wave-vectors: expected 1 to " +
                                std::to_string(max_wave_vectors) + " wave vectors, found " +
                                std::to_string(count));
  }
}

/// Every half-plane wave vector with 0 < |k| <= radius, sorted by (|k|, ny, nx).
std::vector<WaveVector> half_plane_within(const Eigen::Vector2d& box, double radius) {
  const double qx = 2.0 * std::numbers::pi / box.x();
  const double qy = 2.0 * std::numbers::pi / box.y();
  const int mx = static_cast<int>(std::ceil(radius / qx));
  const int my = static_cast<int>(std::ceil(radius / qy));
  std::vector<WaveVector> out;
  for (int ny = 0; ny <= my; ++ny) {
    for (int nx = ny == 0 ? 1 : -mx; nx <= mx; ++nx) {
      const double kx = nx * qx;
      const double ky = ny * qy;
      const double k = std::hypot(kx, ky);
      if (k <= radius) out.push_back({nx, ny, kx, ky, k});
    }
  }
  std::sort(out.begin(), out.end(), [](const WaveVector& a, const WaveVector& b) {
    return std::tie(a.k, a.ny, a.nx) < std::tie(b.k, b.ny, b.nx);
  });
  return out;
}

bool same_shell(double a, double b) {
  return std::abs(a - b) <= shell_tolerance * std::max(a, b);
}

}  // namespace

WaveVectorShells current_wave_vectors(const Eigen::Vector2d& box,
                                      const CurrentCorrelationConfig& params) {
  check_box(box);
  const double q_min = 2.0 * std::numbers::pi / std::max(box.x(), box.y());
  const double cell = 4.0 * std::numbers::pi * std::numbers::pi / (box.x() * box.y());
  std::vector<WaveVector> vectors;
  if (params.k_max) {
    detail::require_positive(*params.k_max, "--kmax", "wave number");
    const double radius = *params.k_max * (1.0 + shell_tolerance);
    // About pi R^2 / 2 vectors per lattice cell: refuse a huge selection before listing it.
    const double estimate = std::numbers::pi * radius * radius / (2.0 * cell);
    if (estimate > 2.0 * static_cast<double>(max_wave_vectors)) {
      throw std::invalid_argument("--kmax: " + detail::number_text(*params.k_max) +
                                  " selects about " + detail::number_text(estimate) +
                                  " wave vectors in this box, at most " +
                                  std::to_string(max_wave_vectors));
    }
    vectors = half_plane_within(box, radius);
    if (vectors.empty()) {
      throw std::invalid_argument("--kmax: " + detail::number_text(*params.k_max) +
                                  " is below the smallest wave number of the box, " +
                                  detail::number_text(q_min) + " 1/sigma");
    }
  } else {
    check_count(params.wave_vectors);
    // A radius that holds the count with room for the last shell, doubled until it does.
    double radius =
        std::sqrt(2.0 * cell * static_cast<double>(params.wave_vectors + 8) / std::numbers::pi) +
        2.0 * q_min;
    for (;;) {
      vectors = half_plane_within(box, radius);
      if (vectors.size() > params.wave_vectors &&
          !same_shell(vectors[params.wave_vectors - 1].k, radius) &&
          vectors.back().k > vectors[params.wave_vectors - 1].k * (1.0 + shell_tolerance)) {
        break;
      }
      radius *= 2.0;
    }
    std::size_t end = params.wave_vectors;
    while (end < vectors.size() && same_shell(vectors[end].k, vectors[end - 1].k)) ++end;
    vectors.resize(end);
  }
  if (vectors.size() > max_wave_vectors) {
    throw std::invalid_argument("--kmax: " + detail::number_text(*params.k_max) + " selects " +
                                std::to_string(vectors.size()) + " wave vectors, at most " +
                                std::to_string(max_wave_vectors));
  }
  WaveVectorShells shells;
  shells.vectors = std::move(vectors);
  for (std::size_t v = 0; v < shells.vectors.size(); ++v) {
    if (v == 0 || !same_shell(shells.vectors[v].k, shells.vectors[v - 1].k)) {
      shells.shell_begin.push_back(v);
    }
  }
  shells.shell_begin.push_back(shells.vectors.size());
  return shells;
}

CurrentSample current_sample(const Eigen::Vector2d& box, std::span<const WaveVector> vectors,
                             std::span<const Eigen::Vector2d> position,
                             std::span<const Eigen::Vector2d> velocity, bool lab_frame,
                             const Eigen::Vector2d& centre) {
  const double qx = 2.0 * std::numbers::pi / box.x();
  const double qy = 2.0 * std::numbers::pi / box.y();
  std::size_t mx = 0;
  std::size_t my = 0;
  for (const WaveVector& w : vectors) {
    mx = std::max(mx, static_cast<std::size_t>(std::abs(w.nx)));
    my = std::max(my, static_cast<std::size_t>(w.ny));
  }
  CurrentSample sample;
  std::vector<Eigen::Vector2d> u;
  sample.temperature = detail::prepare_velocities(velocity, lab_frame, u);
  const std::size_t count = vectors.size();
  std::vector<double> jxr(count), jxi(count), jyr(count), jyi(count);
  std::vector<double> ex_re, ex_im, ey_re, ey_im;
  for (std::size_t j = 0; j < position.size(); ++j) {
    detail::powers(qx, position[j].x(), mx + 1, ex_re, ex_im);
    detail::powers(qy, position[j].y(), my + 1, ey_re, ey_im);
    const double vx = u[j].x();
    const double vy = u[j].y();
    for (std::size_t v = 0; v < count; ++v) {
      const auto ax = static_cast<std::size_t>(std::abs(vectors[v].nx));
      const auto ay = static_cast<std::size_t>(vectors[v].ny);
      const double xr = ex_re[ax];
      const double xi = vectors[v].nx < 0 ? -ex_im[ax] : ex_im[ax];
      const double er = xr * ey_re[ay] - xi * ey_im[ay];
      const double ei = xr * ey_im[ay] + xi * ey_re[ay];
      jxr[v] += vx * er;
      jxi[v] += vx * ei;
      jyr[v] += vy * er;
      jyi[v] += vy * ei;
    }
  }
  sample.par.resize(count);
  sample.perp.resize(count);
  for (std::size_t v = 0; v < count; ++v) {
    const WaveVector& w = vectors[v];
    const std::complex<double> phase =
        lab_frame ? 1.0 : std::polar(1.0, -(w.kx * centre.x() + w.ky * centre.y()));
    const std::complex<double> jx = std::complex<double>(jxr[v], jxi[v]) * phase;
    const std::complex<double> jy = std::complex<double>(jyr[v], jyi[v]) * phase;
    sample.par[v] = (w.kx * jx + w.ky * jy) / w.k;
    sample.perp[v] = (w.kx * jy - w.ky * jx) / w.k;
  }
  return sample;
}

CurrentCorrelation::CurrentCorrelation(const CurrentCorrelationConfig& params) : params_(params) {
  if (params_.k_max) {
    detail::require_positive(*params_.k_max, "--kmax", "wave number");
  } else {
    check_count(params_.wave_vectors);
  }
  if (params_.max_lag) detail::require_positive(*params_.max_lag, "--max-lag", "lag in sigma/v0");
  if (params_.fit_until) {
    detail::require_positive(*params_.fit_until, "--fit-until", "time in sigma/v0");
  }
}

void CurrentCorrelation::accumulate(const formats::Frame& frame) {
  if (frame.velocity.empty()) {
    throw std::invalid_argument("current correlation: the frame has no velocities");
  }
  const Eigen::Vector2d centre =
      params_.lab_frame ? Eigen::Vector2d::Zero()
                        : file_centre_of_mass(frame, "current correlation",
                                              "take lab-frame velocities and phases (--lab-frame)");
  accumulate(frame.box, frame.position, frame.velocity, frame.time, centre);
}

void CurrentCorrelation::accumulate(const Eigen::Vector2d& box,
                                    std::span<const Eigen::Vector2d> position,
                                    std::span<const Eigen::Vector2d> velocity, double time,
                                    const std::optional<Eigen::Vector2d>& centre_given) {
  check_box(box);
  if (position.empty())
    throw std::invalid_argument("current correlation: the frame has no particles");
  if (velocity.size() != position.size()) {
    throw std::invalid_argument("current correlation: the frame has " +
                                std::to_string(velocity.size()) + " velocities for " +
                                std::to_string(position.size()) + " particles");
  }
  if (!std::isfinite(time)) {
    throw std::invalid_argument("current correlation: expected a finite frame time, found " +
                                detail::number_text(time));
  }
  if (samples_.empty()) {
    shells_ = current_wave_vectors(box, params_);
    box_ = box;
    particles_ = position.size();
    series_ = {0};
  } else if ((box - box_).cwiseAbs().maxCoeff() > 1e-12 * box_.maxCoeff()) {
    throw std::invalid_argument(
        "current correlation: the frame's box " + detail::number_text(box.x()) + " x " +
        detail::number_text(box.y()) + " differs from the first frame's " +
        detail::number_text(box_.x()) + " x " + detail::number_text(box_.y()) +
        " (the wave vectors are the first box's)");
  } else if (position.size() != particles_) {
    throw std::invalid_argument("current correlation: the frame has " +
                                std::to_string(position.size()) + " particles, the first " +
                                std::to_string(particles_));
  }
  const Eigen::Vector2d centre =
      params_.lab_frame ? Eigen::Vector2d::Zero() : centre_given.value_or(Eigen::Vector2d::Zero());
  if (!centre.allFinite()) {
    throw std::invalid_argument("current correlation: the centre of mass is not finite");
  }
  samples_.push_back(
      current_sample(box_, shells_.vectors, position, velocity, params_.lab_frame, centre));
  samples_.back().time = time;
  ++series_.back();
}

void CurrentCorrelation::append(const CurrentCorrelation& other, Series how) {
  if (other.samples_.empty()) return;
  if (samples_.empty()) {
    const CurrentCorrelationConfig params = params_;
    *this = other;
    params_ = params;
    return;
  }
  const bool same_vectors =
      other.shells_.vectors.size() == shells_.vectors.size() &&
      std::equal(
          shells_.vectors.begin(), shells_.vectors.end(), other.shells_.vectors.begin(),
          [](const WaveVector& a, const WaveVector& b) { return a.nx == b.nx && a.ny == b.ny; });
  if (!same_vectors || (other.box_ - box_).cwiseAbs().maxCoeff() > 1e-12 * box_.maxCoeff() ||
      other.particles_ != particles_) {
    throw std::invalid_argument(
        "current correlation: cannot append samples of another box, particle number or set of "
        "wave vectors");
  }
  samples_.insert(samples_.end(), other.samples_.begin(), other.samples_.end());
  join_series(series_, other.series_, how);
}

ComputeState CurrentCorrelation::state() const {
  ComputeState s;
  s.series = series_;
  const std::size_t vectors = shells_.vectors.size();
  StateArray time{"time", 1, {}};
  StateArray temperature{"temperature", 1, {}};
  StateArray par{"par", 2 * vectors, {}};
  StateArray perp{"perp", 2 * vectors, {}};
  for (const CurrentSample& f : samples_) {
    time.values.push_back(f.time);
    temperature.values.push_back(f.temperature);
    for (std::size_t v = 0; v < vectors; ++v) {
      par.values.insert(par.values.end(), {f.par[v].real(), f.par[v].imag()});
      perp.values.insert(perp.values.end(), {f.perp[v].real(), f.perp[v].imag()});
    }
  }
  s.arrays = {std::move(time), std::move(temperature), std::move(par), std::move(perp)};
  s.attributes = {{"box_x", box_.x()},
                  {"box_y", box_.y()},
                  {"particles", static_cast<std::int64_t>(particles_)}};
  return s;
}

void CurrentCorrelation::restore(const ComputeState& state) {
  reset();
  box_ = {state.number("box_x"), state.number("box_y")};
  particles_ = static_cast<std::size_t>(state.number("particles"));
  shells_ = current_wave_vectors(box_, params_);
  const std::size_t vectors = shells_.vectors.size();
  const auto& time = state.array("time", 1).values;
  const auto& temperature = state.array("temperature", 1).values;
  const auto& par = state.array("par", 2 * vectors).values;
  const auto& perp = state.array("perp", 2 * vectors).values;
  for (std::size_t f = 0; f < state.samples(); ++f) {
    CurrentSample sample;
    sample.time = time[f];
    sample.temperature = temperature[f];
    for (std::size_t v = 0; v < vectors; ++v) {
      const std::size_t at = 2 * (f * vectors + v);
      sample.par.emplace_back(par[at], par[at + 1]);
      sample.perp.emplace_back(perp[at], perp[at + 1]);
    }
    samples_.push_back(std::move(sample));
  }
  series_ = state.series;
}

void CurrentCorrelation::reset() {
  *this = CurrentCorrelation(params_);
}

double CurrentCorrelation::interval() const {
  double interval = nan;
  std::size_t offset = 0;
  for (std::size_t length : series_) {
    if (length >= 2) {
      const double first = samples_[offset].time;
      const double dt =
          (samples_[offset + length - 1].time - first) / static_cast<double>(length - 1);
      if (!(dt > 0.0)) {
        throw std::invalid_argument("time: expected increasing frame times, found " +
                                    detail::number_text(first) + " to " +
                                    detail::number_text(samples_[offset + length - 1].time));
      }
      for (std::size_t k = 1; k < length; ++k) {
        const double step = samples_[offset + k].time - samples_[offset + k - 1].time;
        if (std::abs(step - dt) > spacing_tolerance * dt) {
          throw std::invalid_argument(
              "time: expected equally spaced frames, found an interval of " +
              detail::number_text(step) + " sigma/v0 between frames at " +
              detail::number_text(samples_[offset + k - 1].time) + " and " +
              detail::number_text(samples_[offset + k].time) + " (mean " + detail::number_text(dt) +
              ")");
        }
      }
      if (std::isnan(interval)) {
        interval = dt;
      } else if (std::abs(dt - interval) > spacing_tolerance * interval) {
        throw std::invalid_argument("time: expected one frame interval for every series, found " +
                                    detail::number_text(interval) + " and " +
                                    detail::number_text(dt) + " sigma/v0");
      }
    }
    offset += length;
  }
  if (std::isnan(interval)) {
    throw std::invalid_argument("time: expected at least two frames for time lags, found " +
                                std::to_string(samples_.size()));
  }
  return interval;
}

std::size_t CurrentCorrelation::lag_frames() const {
  const double dt = interval();
  const std::size_t shortest = *std::min_element(series_.begin(), series_.end());
  std::size_t lags = std::max<std::size_t>(shortest / 4, 1);
  if (params_.max_lag) {
    const double rounded = std::round(*params_.max_lag / dt);
    if (rounded < 1.0) {
      throw std::invalid_argument("--max-lag: " + detail::number_text(*params_.max_lag) +
                                  " sigma/v0 is less than one frame interval (" +
                                  detail::number_text(dt) + " sigma/v0)");
    }
    lags = rounded >= static_cast<double>(shortest) ? shortest : static_cast<std::size_t>(rounded);
  }
  if (lags >= shortest) {
    const std::string asked = params_.max_lag
                                  ? detail::number_text(*params_.max_lag) + " sigma/v0 is "
                                  : "the default lag is ";
    throw std::invalid_argument("--max-lag: " + asked + std::to_string(lags) +
                                " frame intervals of " + detail::number_text(dt) +
                                " sigma/v0; a series of " + std::to_string(shortest) +
                                " frames holds lags of at most " + std::to_string(shortest - 1));
  }
  return lags;
}

namespace {

/// Per block of origins and lag, the sums over the block's origins of one shell's products
/// (1 / (N x shell size)) sum_v Re j(t0 + l) conj(j(t0)), for perp and par: [lag][block].
struct ShellSums {
  std::vector<std::vector<double>> perp, par;
};

ShellSums shell_sums(const std::vector<CurrentSample>& samples,
                     std::span<const std::size_t> origins, std::span<const BlockRange> ranges,
                     std::size_t lags, std::size_t first, std::size_t last, std::size_t particles) {
  const double scale = 1.0 / (static_cast<double>(particles) * static_cast<double>(last - first));
  ShellSums sums{std::vector<std::vector<double>>(lags, std::vector<double>(ranges.size())), {}};
  sums.par = sums.perp;
  for (std::size_t b = 0; b < ranges.size(); ++b) {
    for (std::size_t o = ranges[b].begin; o < ranges[b].end; ++o) {
      const CurrentSample& then = samples[origins[o]];
      for (std::size_t l = 0; l < lags; ++l) {
        const CurrentSample& now = samples[origins[o] + l];
        double perp = 0.0;
        double par = 0.0;
        for (std::size_t v = first; v < last; ++v) {
          perp += (now.perp[v] * std::conj(then.perp[v])).real();
          par += (now.par[v] * std::conj(then.par[v])).real();
        }
        sums.perp[l][b] += scale * perp;
        sums.par[l][b] += scale * par;
      }
    }
  }
  return sums;
}

}  // namespace

CurrentCorrelationResult CurrentCorrelation::result(std::size_t blocks) const {
  if (samples_.empty()) throw std::invalid_argument("current correlation: no frame accumulated");
  CurrentCorrelationResult r;
  r.interval = interval();
  r.lag_frames = lag_frames();
  r.density = static_cast<double>(particles_) / (box_.x() * box_.y());
  r.frames = samples_.size();
  const std::size_t lags = r.lag_frames + 1;
  for (std::size_t l = 0; l < lags; ++l) r.lag_time.push_back(static_cast<double>(l) * r.interval);

  // Origins: the first n - L frames of each series, as global sample indices, in blocks.
  std::vector<std::size_t> origin_counts;
  std::vector<std::size_t> origins;
  std::size_t offset = 0;
  for (std::size_t length : series_) {
    origin_counts.push_back(length - r.lag_frames);
    for (std::size_t t = 0; t + r.lag_frames < length; ++t) origins.push_back(offset + t);
    offset += length;
  }
  r.origins = origins.size();
  const std::size_t fewest = *std::min_element(origin_counts.begin(), origin_counts.end());
  r.blocks = std::clamp<std::size_t>(blocks, 1, fewest);
  const std::vector<BlockRange> ranges = blocks_within(origin_counts, r.blocks);
  // Each block's sums act as one sample of block_ratio: the same estimate as the per-origin
  // values in those blocks (ratio of the block's sums, spread of the block ratios).
  std::vector<BlockRange> each(ranges.size());
  std::vector<double> block_origins(ranges.size());
  for (std::size_t b = 0; b < ranges.size(); ++b) {
    each[b] = {b, b + 1};
    block_origins[b] = static_cast<double>(ranges[b].end - ranges[b].begin);
  }

  for (std::size_t s = 0; s < shells_.shells(); ++s) {
    const std::size_t first = shells_.shell_begin[s];
    const std::size_t last = shells_.shell_begin[s + 1];
    r.k.push_back(shells_.vectors[first].k);
    r.wave_vectors.push_back(static_cast<double>(last - first));
    const ShellSums sums = shell_sums(samples_, origins, ranges, lags, first, last, particles_);
    r.c_perp.emplace_back();
    r.c_par.emplace_back();
    r.c_perp_norm.emplace_back();
    r.c_par_norm.emplace_back();
    std::vector<double> y, e;
    std::vector<std::vector<double>> block_y(r.blocks >= 2 ? ranges.size() : 0,
                                             std::vector<double>(lags));
    for (std::size_t l = 0; l < lags; ++l) {
      r.c_perp.back().push_back(block_ratio(sums.perp[l], block_origins, each));
      r.c_par.back().push_back(block_ratio(sums.par[l], block_origins, each));
      r.c_perp_norm.back().push_back(block_ratio(sums.perp[l], sums.perp[0], each));
      r.c_par_norm.back().push_back(block_ratio(sums.par[l], sums.par[0], each));
      y.push_back(r.c_perp_norm.back().back().mean);
      e.push_back(r.c_perp_norm.back().back().error);
      for (std::size_t b = 0; b < block_y.size(); ++b)
        block_y[b][l] = sums.perp[l][b] / sums.perp[0][b];
    }
    const ViscosityFit fit = fit_exponential_decay(r.lag_time, y, e, block_y, params_.fit_until);
    const double k2 = r.k.back() * r.k.back();
    r.fit.push_back(fit);
    r.nu.push_back({fit.rate / k2, fit.rate_error / k2, r.blocks});
    r.eta.push_back({r.density * fit.rate / k2, r.density * fit.rate_error / k2, r.blocks});
  }

  std::vector<double> temperatures;
  for (const CurrentSample& sample : samples_) temperatures.push_back(sample.temperature);
  const std::size_t shortest = *std::min_element(series_.begin(), series_.end());
  r.temperature = block_ratio(temperatures, std::vector<double>(temperatures.size(), 1.0),
                              blocks_within(series_, std::clamp<std::size_t>(blocks, 1, shortest)));
  return r;
}

}  // namespace gran::analysis
