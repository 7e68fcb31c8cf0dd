#include "gran/analysis/collision_distribution.hpp"

#include <cmath>
#include <cstddef>
#include <limits>
#include <stdexcept>
#include <string>

#include "number_text.hpp"

namespace gran::analysis {
namespace {

constexpr double nan = std::numeric_limits<double>::quiet_NaN();

}  // namespace

double elastic_relative_speed_density(double x) {
  return x < 0.0 ? 0.0 : x * x * std::exp(-x * x / 4.0) / (2.0 * std::sqrt(M_PI));
}

double elastic_relative_speed_cdf(double x) {
  return x <= 0.0 ? 0.0 : std::erf(x / 2.0) - x * std::exp(-x * x / 4.0) / std::sqrt(M_PI);
}

double elastic_approach_speed_density(double x) {
  return x < 0.0 ? 0.0 : 0.5 * x * std::exp(-x * x / 4.0);
}

double elastic_approach_speed_cdf(double x) {
  return x <= 0.0 ? 0.0 : -std::expm1(-x * x / 4.0);
}

CollisionDistribution::CollisionDistribution(const CollisionDistributionConfig& params)
    : params_(params) {
  detail::require_positive(params_.temperature, "collisions", "temperature");
  detail::require_positive(params_.bin_width, "--bin-width", "width");
  if (!(params_.x_max > params_.bin_width) || !std::isfinite(params_.x_max) ||
      params_.x_max / params_.bin_width > 1e6) {
    throw std::invalid_argument(
        "--xmax: expected a value above the bin width and below 1e6 bins, "
        "found " +
        detail::number_text(params_.x_max));
  }
  bins_ = static_cast<std::size_t>(std::ceil(params_.x_max / params_.bin_width - 1e-9));
}

double CollisionDistribution::bin_lower(std::size_t bin) const {
  return static_cast<double>(bin) * params_.bin_width;
}

double CollisionDistribution::bin_upper(std::size_t bin) const {
  return std::min(params_.x_max, static_cast<double>(bin + 1) * params_.bin_width);
}

void CollisionDistribution::accumulate(std::span<const formats::CollisionRecord> block) {
  if (block.empty()) return;
  Block b;
  b.vc_counts.assign(bins_ + 1, 0.0);
  b.u_counts.assign(bins_ + 1, 0.0);
  const double scale = 1.0 / std::sqrt(params_.temperature);
  auto bin_of = [&](double x) {
    if (!(x >= 0.0)) {
      throw std::invalid_argument("collisions: negative or non-finite collision speed");
    }
    if (x >= params_.x_max) return bins_;
    return std::min(bins_ - 1, static_cast<std::size_t>(x / params_.bin_width));
  };
  for (const auto& record : block) {
    const double vc = record.relative_speed * scale;
    const double u = record.approach_speed * scale;
    b.vc_counts[bin_of(vc)] += 1.0;
    b.u_counts[bin_of(u)] += 1.0;
    b.n += 1.0;
    b.vc2 += vc * vc;
    b.u2 += u * u;
    b.vc += vc;
  }
  collisions_ += block.size();
  blocks_.push_back(std::move(b));
  if (series_.empty()) series_.push_back(0);
  ++series_.back();
}

void CollisionDistribution::reset() {
  blocks_.clear();
  series_.clear();
  collisions_ = 0;
}

void CollisionDistribution::append(const CollisionDistribution& other, Series how) {
  if (other.bins_ != bins_ || other.params_.bin_width != params_.bin_width) {
    throw std::invalid_argument("collisions: cannot append a distribution with other bins");
  }
  blocks_.insert(blocks_.end(), other.blocks_.begin(), other.blocks_.end());
  join_series(series_, other.series_, how);
  collisions_ += other.collisions_;
}

namespace {

constexpr std::size_t block_sums = 4;  ///< n, vc2, u2, vc of a Block

}  // namespace

ComputeState CollisionDistribution::state() const {
  ComputeState s;
  s.series = series_;
  StateArray vc{"vc_counts", bins_ + 1, {}};
  StateArray u{"u_counts", bins_ + 1, {}};
  StateArray sums{"sums", block_sums, {}};
  for (const Block& b : blocks_) {
    vc.values.insert(vc.values.end(), b.vc_counts.begin(), b.vc_counts.end());
    u.values.insert(u.values.end(), b.u_counts.begin(), b.u_counts.end());
    sums.values.insert(sums.values.end(), {b.n, b.vc2, b.u2, b.vc});
  }
  s.arrays = {std::move(vc), std::move(u), std::move(sums)};
  return s;
}

void CollisionDistribution::restore(const ComputeState& state) {
  const auto& vc = state.array("vc_counts", bins_ + 1).values;
  const auto& u = state.array("u_counts", bins_ + 1).values;
  const auto& sums = state.array("sums", block_sums).values;
  reset();
  const auto width = static_cast<std::ptrdiff_t>(bins_ + 1);
  for (std::size_t k = 0; k < state.samples(); ++k) {
    Block b;
    const auto at = static_cast<std::ptrdiff_t>(k) * width;
    b.vc_counts.assign(vc.begin() + at, vc.begin() + at + width);
    b.u_counts.assign(u.begin() + at, u.begin() + at + width);
    const double* sum = sums.data() + k * block_sums;
    b.n = sum[0];
    b.vc2 = sum[1];
    b.u2 = sum[2];
    b.vc = sum[3];
    collisions_ += static_cast<std::size_t>(b.n);
    blocks_.push_back(std::move(b));
  }
  series_ = state.series;
}

CollisionDistribution::Result CollisionDistribution::result() const {
  return {relative_speed(), approach_speed(), mean_square_relative_speed(),
          mean_square_approach_speed(), mean_relative_speed()};
}

CollisionDistribution::Histogram CollisionDistribution::histogram(
    std::vector<double> Block::*counts, double (*cdf)(double)) const {
  Histogram h;
  h.density.assign(bins_, nan);
  h.error.assign(bins_, nan);
  h.elastic.resize(bins_);
  for (std::size_t b = 0; b < bins_; ++b) {
    h.elastic[b] = (cdf(bin_upper(b)) - cdf(bin_lower(b))) / (bin_upper(b) - bin_lower(b));
  }
  if (collisions_ == 0) {
    h.overflow_fraction = nan;
    h.hellinger = nan;
    return h;
  }
  std::vector<double> total(bins_ + 1, 0.0);
  for (const auto& block : blocks_) {
    for (std::size_t b = 0; b <= bins_; ++b) total[b] += (block.*counts)[b];
  }
  const auto n = static_cast<double>(collisions_);
  double overlap = 0.0;
  for (std::size_t b = 0; b < bins_; ++b) {
    const double width = bin_upper(b) - bin_lower(b);
    h.density[b] = total[b] / (n * width);
    overlap += std::sqrt(total[b] / n * h.elastic[b] * width);
  }
  h.overflow_fraction = total[bins_] / n;
  overlap += std::sqrt(h.overflow_fraction * (1.0 - cdf(params_.x_max)));
  h.hellinger = std::sqrt(std::max(0.0, 1.0 - overlap));
  if (blocks_.size() >= 2) {
    // Error bars: the spread of the per-block densities (equal-weight blocks).
    std::vector<std::vector<double>> per_block;
    for (const auto& block : blocks_) {
      std::vector<double> density(bins_);
      for (std::size_t b = 0; b < bins_; ++b) {
        density[b] = (block.*counts)[b] / (block.n * (bin_upper(b) - bin_lower(b)));
      }
      per_block.push_back(std::move(density));
    }
    const auto stats = block_average_bins(per_block, per_block.size());
    for (std::size_t b = 0; b < bins_; ++b) h.error[b] = stats[b].error;
  }
  return h;
}

CollisionDistribution::Histogram CollisionDistribution::relative_speed() const {
  return histogram(&Block::vc_counts, &elastic_relative_speed_cdf);
}

CollisionDistribution::Histogram CollisionDistribution::approach_speed() const {
  return histogram(&Block::u_counts, &elastic_approach_speed_cdf);
}

MeanError CollisionDistribution::block_mean(double Block::*sum) const {
  if (blocks_.empty()) return {nan, nan, 0};
  std::vector<double> num;
  std::vector<double> den;
  double total = 0.0;
  for (const auto& block : blocks_) {
    num.push_back(block.*sum);
    den.push_back(block.n);
    total += block.*sum;
  }
  MeanError result = block_ratio(num, den, blocks_.size());
  result.mean = total / static_cast<double>(collisions_);
  return result;
}

MeanError CollisionDistribution::mean_square_relative_speed() const {
  return block_mean(&Block::vc2);
}

MeanError CollisionDistribution::mean_square_approach_speed() const {
  return block_mean(&Block::u2);
}

MeanError CollisionDistribution::mean_relative_speed() const {
  return block_mean(&Block::vc);
}

}  // namespace gran::analysis
