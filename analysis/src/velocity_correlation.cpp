#include "gran/analysis/velocity_correlation.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <tuple>
#include <utility>

#include "number_text.hpp"

namespace gran::analysis {
namespace {

void add_into(CorrelationSums& into, const CorrelationSums& from, std::size_t first_bin,
              std::size_t end_bin) {
  for (std::size_t b = first_bin; b < end_bin; ++b) {
    into.par[b] += from.par[b];
    into.perp[b] += from.perp[b];
    into.pairs[b] += from.pairs[b];
  }
}

std::vector<double> ratio(const std::vector<double>& num, const std::vector<double>& den) {
  std::vector<double> out(num.size());
  for (std::size_t b = 0; b < num.size(); ++b) {
    out[b] = den[b] > 0.0 ? num[b] / den[b] : std::numeric_limits<double>::quiet_NaN();
  }
  return out;
}

/// Value = sum over all frames of numerator / sum of pairs; error = block_ratio's spread.
/// Both inputs are indexed [bin][frame].
std::pair<std::vector<double>, std::vector<double>> ratio_columns(
    const std::vector<std::vector<double>>& numerator,
    const std::vector<std::vector<double>>& pairs, std::size_t blocks) {
  constexpr double nan = std::numeric_limits<double>::quiet_NaN();
  const std::size_t bins = pairs.size();
  std::vector<double> value(bins, nan);
  std::vector<double> error(bins, nan);
  for (std::size_t b = 0; b < bins; ++b) {
    double num = 0.0;
    double den = 0.0;
    for (std::size_t f = 0; f < pairs[b].size(); ++f) {
      num += numerator[b][f];
      den += pairs[b][f];
    }
    if (den > 0.0) value[b] = num / den;
    if (blocks >= 2 && den > 0.0) error[b] = block_ratio(numerator[b], pairs[b], blocks).error;
  }
  return {std::move(value), std::move(error)};
}

}  // namespace

CorrelationMethod parse_correlation_method(const std::string& text) {
  if (text == "auto") return CorrelationMethod::automatic;
  if (text == "exact") return CorrelationMethod::exact;
  if (text == "fft") return CorrelationMethod::fft;
  throw std::invalid_argument("--method: expected auto, exact or fft, found '" + text + "'");
}

std::string to_string(CorrelationMethod method) {
  switch (method) {
    case CorrelationMethod::automatic:
      return "auto";
    case CorrelationMethod::exact:
      return "exact";
    case CorrelationMethod::fft:
      return "fft";
  }
  return "auto";
}

double default_grid_spacing(double dr) {
  return std::min(0.5 * dr, 0.25);
}

VelocityCorrelation::VelocityCorrelation(const VelocityCorrelationParams& params)
    : params_(params) {
  if (!(params_.dr > 0.0) || !std::isfinite(params_.dr)) {
    throw std::invalid_argument("--dr: expected a positive bin width, found " +
                                detail::number_text(params_.dr));
  }
  if (!(params_.r_max > 0.0) || !std::isfinite(params_.r_max)) {
    throw std::invalid_argument("--rmax: expected a positive radius, found " +
                                detail::number_text(params_.r_max));
  }
  if (params_.r_max / params_.dr > 1e7) {
    throw std::invalid_argument("--dr: " + detail::number_text(params_.dr) +
                                " makes more than 1e7 bins up to " +
                                detail::number_text(params_.r_max));
  }
  if (params_.grid_spacing < 0.0 || !std::isfinite(params_.grid_spacing)) {
    throw std::invalid_argument("correlation: grid spacing must be positive (or 0 for default)");
  }
  if (params_.grid_spacing == 0.0) params_.grid_spacing = default_grid_spacing(params_.dr);
  bins_ = static_cast<std::size_t>(std::ceil(params_.r_max / params_.dr - 1e-9));
}

double VelocityCorrelation::bin_lower(std::size_t bin) const {
  return static_cast<double>(bin) * params_.dr;
}

double VelocityCorrelation::bin_upper(std::size_t bin) const {
  return std::min(params_.r_max, static_cast<double>(bin + 1) * params_.dr);
}

void VelocityCorrelation::accumulate(const FrameView& frame) {
  if (frame.velocity.empty()) {
    throw std::invalid_argument("correlation: the frame has no velocities");
  }
  if (frame.velocity.size() != frame.size()) {
    throw std::invalid_argument("correlation: the frame has " +
                                std::to_string(frame.velocity.size()) + " velocities for " +
                                std::to_string(frame.size()) + " particles");
  }
  if (frame.size() < 2) throw std::invalid_argument("correlation: a frame needs two particles");
  const double half_box = 0.5 * std::min(frame.box.x(), frame.box.y());
  if (params_.r_max > half_box * (1.0 + 1e-12)) {
    throw std::invalid_argument("--rmax: expected at most half the box, " +
                                detail::number_text(half_box) + " sigma, found " +
                                detail::number_text(params_.r_max));
  }

  Eigen::Vector2d mean = Eigen::Vector2d::Zero();
  for (const auto& v : frame.velocity) mean += v;
  mean /= static_cast<double>(frame.size());
  std::vector<Eigen::Vector2d> velocity(frame.velocity.begin(), frame.velocity.end());
  double thermal = 0.0;
  for (auto& v : velocity) {
    thermal += (v - mean).squaredNorm();
    if (!params_.lab_frame) v -= mean;
  }
  const double temperature = thermal / (2.0 * static_cast<double>(frame.size()));

  const double dr = params_.dr;
  const double r_max = params_.r_max;
  CorrelationSums sums(bins_);
  grid_spacing_used_ = 0.0;
  Eigen::Vector2d spacing{0.0, 0.0};
  switch (params_.method) {
    case CorrelationMethod::exact:
      sums = correlation_sums_exact(frame, velocity, dr, r_max);
      method_used_ = "exact";
      break;
    case CorrelationMethod::fft:
      sums = fft_.compute(frame, velocity, dr, r_max, 0.0, params_.grid_spacing, &spacing);
      method_used_ = "fft";
      break;
    case CorrelationMethod::automatic: {
      // The exact part covers whole bins: up to the first bin edge at or above exact_below.
      const auto exact_bins =
          std::min(bins_, static_cast<std::size_t>(std::ceil(params_.exact_below / dr - 1e-9)));
      const double split = std::min(r_max, static_cast<double>(exact_bins) * dr);
      if (exact_bins >= bins_ || r_max <= params_.exact_up_to) {
        sums = correlation_sums_exact(frame, velocity, dr, r_max);
        method_used_ = "exact";
        break;
      }
      const CorrelationSums near = correlation_sums_exact(frame, velocity, dr, split);
      add_into(sums, near, 0, exact_bins);
      const CorrelationSums far =
          fft_.compute(frame, velocity, dr, r_max, split, params_.grid_spacing, &spacing);
      add_into(sums, far, exact_bins, bins_);
      method_used_ = "exact+fft";
      break;
    }
  }
  grid_spacing_used_ = std::max(spacing.x(), spacing.y());
  per_frame_.push_back(std::move(sums));
  temperatures_.push_back(temperature);
}

void VelocityCorrelation::reset() {
  per_frame_.clear();
  temperatures_.clear();
  method_used_.clear();
  grid_spacing_used_ = 0.0;
}

CorrelationSums VelocityCorrelation::totals() const {
  CorrelationSums total(bins_);
  for (const auto& f : per_frame_) add_into(total, f, 0, bins_);
  return total;
}

std::vector<double> VelocityCorrelation::par() const {
  const CorrelationSums t = totals();
  return ratio(t.par, t.pairs);
}

std::vector<double> VelocityCorrelation::perp() const {
  const CorrelationSums t = totals();
  return ratio(t.perp, t.pairs);
}

CorrelationResult VelocityCorrelation::result(std::size_t blocks) const {
  constexpr double nan = std::numeric_limits<double>::quiet_NaN();
  const std::size_t nframes = frames();
  if (nframes == 0) throw std::logic_error("correlation: no frame accumulated yet");
  if (blocks < 1) throw std::invalid_argument("--blocks: expected at least 1, found 0");
  CorrelationResult res;
  res.frames = nframes;
  res.blocks = std::min(blocks, nframes);
  std::vector<std::vector<double>> pairs(bins_, std::vector<double>(nframes));
  std::vector<std::vector<double>> par(bins_, std::vector<double>(nframes));
  std::vector<std::vector<double>> perp(bins_, std::vector<double>(nframes));
  std::vector<std::vector<double>> par_t(bins_, std::vector<double>(nframes));
  std::vector<std::vector<double>> perp_t(bins_, std::vector<double>(nframes));
  for (std::size_t f = 0; f < nframes; ++f) {
    const CorrelationSums& s = per_frame_[f];
    const double t = temperatures_[f];
    for (std::size_t b = 0; b < bins_; ++b) {
      pairs[b][f] = s.pairs[b];
      par[b][f] = s.par[b];
      perp[b][f] = s.perp[b];
      par_t[b][f] = t > 0.0 ? s.par[b] / t : nan;
      perp_t[b][f] = t > 0.0 ? s.perp[b] / t : nan;
    }
  }
  res.r.resize(bins_);
  res.r_lower.resize(bins_);
  res.r_upper.resize(bins_);
  res.pairs.resize(bins_);
  for (std::size_t b = 0; b < bins_; ++b) {
    res.r_lower[b] = bin_lower(b);
    res.r_upper[b] = bin_upper(b);
    res.r[b] = 0.5 * (res.r_lower[b] + res.r_upper[b]);
    double total = 0.0;
    for (double c : pairs[b]) total += c;
    res.pairs[b] = total / static_cast<double>(nframes);
  }
  std::tie(res.par, res.par_error) = ratio_columns(par, pairs, res.blocks);
  std::tie(res.perp, res.perp_error) = ratio_columns(perp, pairs, res.blocks);
  std::tie(res.par_over_t, res.par_over_t_error) = ratio_columns(par_t, pairs, res.blocks);
  std::tie(res.perp_over_t, res.perp_over_t_error) = ratio_columns(perp_t, pairs, res.blocks);
  double t_all = 0.0;
  for (double t : temperatures_) t_all += t;
  res.temperature = t_all / static_cast<double>(nframes);
  res.temperature_error = block_average(temperatures_, res.blocks).error;
  return res;
}

}  // namespace gran::analysis
