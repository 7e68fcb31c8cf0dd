#include "gran/analysis/velocity_correlation.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "gran/analysis/block_average.hpp"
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

}  // namespace

namespace {

constexpr std::pair<CorrelationMethod, std::string_view> method_names[] = {
    {CorrelationMethod::automatic, "auto"},
    {CorrelationMethod::exact, "exact"},
    {CorrelationMethod::fft, "fft"}};

}  // namespace

CorrelationMethod parse_correlation_method(const std::string& text) {
  return detail::parse_name<CorrelationMethod>(method_names, text, "--method");
}

std::string to_string(CorrelationMethod method) {
  return detail::name_of<CorrelationMethod>(method_names, method);
}

double default_grid_spacing(double dr) {
  return std::min(0.5 * dr, 0.25);
}

VelocityCorrelation::VelocityCorrelation(const VelocityCorrelationConfig& params)
    : params_(params) {
  detail::require_positive(params_.dr, "--dr", "bin width");
  detail::require_positive(params_.r_max, "--rmax", "radius");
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
  if (series_.empty()) series_.push_back(0);
  ++series_.back();
}

void VelocityCorrelation::reset() {
  per_frame_.clear();
  temperatures_.clear();
  series_.clear();
  method_used_.clear();
  grid_spacing_used_ = 0.0;
}

CorrelationSums VelocityCorrelation::totals() const {
  CorrelationSums total(bins_);
  for (const auto& f : per_frame_) add_into(total, f, 0, bins_);
  return total;
}

void VelocityCorrelation::append(const VelocityCorrelation& other, Series how) {
  if (other.bins_ != bins_ || other.params_.dr != params_.dr) {
    throw std::invalid_argument(
        "velocity correlation: cannot append " + std::to_string(other.bins_) + " bins of width " +
        detail::number_text(other.params_.dr) + " to " + std::to_string(bins_) + " of width " +
        detail::number_text(params_.dr));
  }
  per_frame_.insert(per_frame_.end(), other.per_frame_.begin(), other.per_frame_.end());
  temperatures_.insert(temperatures_.end(), other.temperatures_.begin(), other.temperatures_.end());
  join_series(series_, other.series_, how);
  method_used_ = other.method_used_;
  grid_spacing_used_ = other.grid_spacing_used_;
}

ComputeState VelocityCorrelation::state() const {
  ComputeState s;
  s.series = series_;
  StateArray par{"par", bins_, {}};
  StateArray perp{"perp", bins_, {}};
  StateArray pairs{"pairs", bins_, {}};
  for (const CorrelationSums& f : per_frame_) {
    par.values.insert(par.values.end(), f.par.begin(), f.par.end());
    perp.values.insert(perp.values.end(), f.perp.begin(), f.perp.end());
    pairs.values.insert(pairs.values.end(), f.pairs.begin(), f.pairs.end());
  }
  s.arrays = {std::move(par), std::move(perp), std::move(pairs),
              StateArray{"temperature", 1, temperatures_}};
  s.attributes = {{"method_used", method_used_}, {"grid_spacing_used", grid_spacing_used_}};
  return s;
}

void VelocityCorrelation::restore(const ComputeState& state) {
  const auto& par = state.array("par", bins_).values;
  const auto& perp = state.array("perp", bins_).values;
  const auto& pairs = state.array("pairs", bins_).values;
  reset();
  for (std::size_t f = 0; f < state.samples(); ++f) {
    CorrelationSums sums(bins_);
    const auto from = static_cast<std::ptrdiff_t>(f * bins_);
    const auto to = from + static_cast<std::ptrdiff_t>(bins_);
    std::copy(par.begin() + from, par.begin() + to, sums.par.begin());
    std::copy(perp.begin() + from, perp.begin() + to, sums.perp.begin());
    std::copy(pairs.begin() + from, pairs.begin() + to, sums.pairs.begin());
    per_frame_.push_back(std::move(sums));
  }
  temperatures_ = state.array("temperature", 1).values;
  series_ = state.series;
  method_used_ = state.text("method_used");
  grid_spacing_used_ = state.number("grid_spacing_used");
}

CorrelationResult VelocityCorrelation::result(std::size_t blocks) const {
  if (per_frame_.empty()) throw std::logic_error("velocity correlation: result() before any frame");
  constexpr double nan = std::numeric_limits<double>::quiet_NaN();
  const std::size_t frames = per_frame_.size();
  CorrelationResult r;
  r.frames = frames;
  r.blocks = std::min(blocks, *std::min_element(series_.begin(), series_.end()));
  const std::vector<BlockRange> ranges =
      r.blocks >= 1 ? blocks_within(series_, r.blocks) : std::vector<BlockRange>{};

  // One bin's per-frame series: numerator and pair count; value from all frames, error from
  // the spread of the per-block ratios.
  std::vector<double> pairs(frames);
  std::vector<double> numerator(frames);
  const auto ratio_of = [&](std::vector<double>& value, std::vector<double>& error, std::size_t bin,
                            auto per_frame) {
    double num = 0.0;
    double den = 0.0;
    for (std::size_t f = 0; f < frames; ++f) {
      numerator[f] = per_frame(f);
      num += numerator[f];
      den += pairs[f];
    }
    value[bin] = den > 0.0 ? num / den : nan;
    error[bin] = r.blocks >= 2 && den > 0.0 ? block_ratio(numerator, pairs, ranges).error : nan;
  };
  for (auto* column :
       {&r.r, &r.r_lower, &r.r_upper, &r.pairs, &r.par, &r.par_error, &r.perp, &r.perp_error,
        &r.par_over_t, &r.par_over_t_error, &r.perp_over_t, &r.perp_over_t_error}) {
    column->assign(bins_, nan);
  }
  const auto over_t = [this](std::size_t f, double value) {
    const double t = temperatures_[f];
    return t > 0.0 ? value / t : nan;
  };
  for (std::size_t b = 0; b < bins_; ++b) {
    r.r_lower[b] = bin_lower(b);
    r.r_upper[b] = bin_upper(b);
    r.r[b] = 0.5 * (r.r_lower[b] + r.r_upper[b]);
    double total = 0.0;
    for (std::size_t f = 0; f < frames; ++f) {
      pairs[f] = per_frame_[f].pairs[b];
      total += pairs[f];
    }
    r.pairs[b] = total / static_cast<double>(frames);
    ratio_of(r.par, r.par_error, b, [&](std::size_t f) { return per_frame_[f].par[b]; });
    ratio_of(r.perp, r.perp_error, b, [&](std::size_t f) { return per_frame_[f].perp[b]; });
    ratio_of(r.par_over_t, r.par_over_t_error, b,
             [&](std::size_t f) { return over_t(f, per_frame_[f].par[b]); });
    ratio_of(r.perp_over_t, r.perp_over_t_error, b,
             [&](std::size_t f) { return over_t(f, per_frame_[f].perp[b]); });
  }
  const std::vector<double> ones(frames, 1.0);
  r.temperature_error = block_ratio(temperatures_, ones, ranges).error;
  double t_all = 0.0;
  for (double t : temperatures_) t_all += t;
  r.temperature = t_all / static_cast<double>(frames);
  return r;
}

std::vector<double> VelocityCorrelation::par() const {
  const CorrelationSums t = totals();
  return ratio(t.par, t.pairs);
}

std::vector<double> VelocityCorrelation::perp() const {
  const CorrelationSums t = totals();
  return ratio(t.perp, t.pairs);
}

}  // namespace gran::analysis
