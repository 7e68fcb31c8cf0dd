#include "gran/analysis/flow_field.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <span>
#include <stdexcept>
#include <string>

#include "flow_field_kernel.hpp"
#include "number_text.hpp"

namespace gran::analysis {
namespace {

constexpr double nan = std::numeric_limits<double>::quiet_NaN();

using detail::number_text;

/// True if every block of `blocks` (at least two) has a positive sum of `counts`.
bool every_block_has(std::span<const double> counts, std::span<const BlockRange> blocks) {
  if (blocks.size() < 2) return true;
  for (const BlockRange& block : blocks) {
    double in_block = 0.0;
    for (std::size_t f = block.begin; f < block.end; ++f) in_block += counts[f];
    if (!(in_block > 0.0)) return false;
  }
  return true;
}

/// The longest off-origin vector of the eq. 6 field, its error and its ratio to the origin.
void locate_longest(FlowFieldResult& r) {
  r.longest = nan;
  r.longest_error = nan;
  for (std::size_t b = 0; b < r.grid.bins(); ++b) {
    if (b == r.grid.origin_index()) continue;
    const double length = std::hypot(r.u_x[b], r.u_y[b]);
    if (std::isfinite(length) && !(length <= r.longest)) {
      r.longest = length;
      r.longest_index = b;
    }
  }
  if (std::isfinite(r.longest) && r.longest > 0.0) {
    const std::size_t b = r.longest_index;
    r.longest_error = std::hypot(r.u_x[b] * r.u_x_error[b], r.u_y[b] * r.u_y_error[b]) / r.longest;
  }
  r.ratio = r.longest / r.origin.mean;
  r.ratio_error =
      std::abs(r.ratio) * std::hypot(r.longest_error / r.longest, r.origin.error / r.origin.mean);
}

void check_frame(const FrameView& frame, const char* which) {
  if (frame.velocity.size() != frame.size()) {
    throw std::invalid_argument(std::string("flow field: the ") + which +
                                " frame has no velocities (" +
                                std::to_string(frame.velocity.size()) + " for " +
                                std::to_string(frame.size()) + " particles)");
  }
  if (!(frame.box.x() > 0.0) || !(frame.box.y() > 0.0)) {
    throw std::invalid_argument(std::string("flow field: the ") + which +
                                " frame has a non-positive box");
  }
}

}  // namespace

FlowField::FlowField(const FlowFieldConfig& options) : options_(options) {
  detail::require_positive(options.extent, "--extent", "half-width in sigma");
  detail::require_positive(options.bin, "--bin", "bin size in sigma");
  if (options.bin > options.extent) {
    throw std::invalid_argument("--bin " + number_text(options.bin) +
                                ": expected at most the --extent " + number_text(options.extent));
  }
  const double half_bins = std::floor(options.extent / options.bin * (1.0 + 1e-12));
  if (half_bins > 2000.0) {
    throw std::invalid_argument(
        "--extent / --bin: at most 2000 bins on each side of the origin, "
        "found " +
        number_text(half_bins));
  }
  grid_.bin = options.bin;
  grid_.half_bins = static_cast<int>(half_bins);
}

void FlowField::check_box(const Eigen::Vector2d& box) const {
  const double reach = grid_.half_width() * std::sqrt(2.0);
  const double shorter = box.minCoeff();
  if (!(reach < 0.5 * shorter)) {
    throw std::invalid_argument("--extent " + number_text(options_.extent) +
                                ": the grid's half-diagonal " + number_text(reach) +
                                " sigma must be below half the box edge, " +
                                number_text(0.5 * shorter) + " sigma");
  }
}

void FlowField::append(const FlowField& other, Series how) {
  if (other.grid_.bin != grid_.bin || other.grid_.half_bins != grid_.half_bins) {
    throw std::invalid_argument("flow field: cannot append a field on a different grid");
  }
  sums_.insert(sums_.end(), other.sums_.begin(), other.sums_.end());
  join_series(series_, other.series_, how);
}

void FlowField::accumulate(const FrameView& frame) {
  accumulate(frame, frame);
}

void FlowField::accumulate(const FrameView& origin, const FrameView& later,
                           const Eigen::Vector2d& displacement) {
  check_frame(origin, "origin");
  check_frame(later, "later");
  if (origin.size() != later.size()) {
    throw std::invalid_argument("flow field: origin and later frames hold " +
                                std::to_string(origin.size()) + " and " +
                                std::to_string(later.size()) + " particles");
  }
  if ((origin.box - later.box).cwiseAbs().maxCoeff() > 1e-9 * origin.box.maxCoeff()) {
    throw std::invalid_argument("flow field: origin and later frames have different boxes");
  }
  check_box(origin.box);
  if (!displacement.allFinite()) {
    throw std::invalid_argument("flow field: the centre of mass's displacement is not finite");
  }
  FlowFieldSums sums = detail::flow_field_sums(
      origin, later, grid_, options_.subtract_mean_velocity, options_.threads, displacement);
  sums.density = static_cast<double>(origin.size() - std::min<std::size_t>(origin.size(), 1)) /
                 (origin.box.x() * origin.box.y());
  sums_.push_back(std::move(sums));
  if (series_.empty()) series_.push_back(0);
  ++series_.back();
}

FlowFieldSums FlowField::total() const {
  FlowFieldSums total;
  total.sum_x.assign(grid_.bins(), 0.0);
  total.sum_y.assign(grid_.bins(), 0.0);
  total.count.assign(grid_.bins(), 0.0);
  for (const FlowFieldSums& s : sums_) {
    for (std::size_t b = 0; b < grid_.bins(); ++b) {
      total.sum_x[b] += s.sum_x[b];
      total.sum_y[b] += s.sum_y[b];
      total.count[b] += s.count[b];
    }
    total.centres += s.centres;
    total.skipped += s.skipped;
    total.origin_x += s.origin_x;
    total.origin_y += s.origin_y;
    total.density += s.density;
  }
  if (!sums_.empty()) total.density /= static_cast<double>(sums_.size());
  return total;
}

FlowFieldResult FlowField::result(std::size_t error_blocks) const {
  if (sums_.empty()) throw std::logic_error("flow field: result() before any accumulate()");
  const FlowFieldSums all = total();
  const std::size_t n_bins = grid_.bins();
  const std::size_t frames = sums_.size();
  const std::size_t shortest = *std::min_element(series_.begin(), series_.end());
  const std::size_t blocks = std::max<std::size_t>(1, std::min(error_blocks, shortest));
  const std::vector<BlockRange> ranges = blocks_within(series_, blocks);

  FlowFieldResult r;
  r.grid = grid_;
  r.frames = frames;
  r.centres = all.centres;
  r.skipped = all.skipped;
  r.error_blocks = blocks;
  r.count = all.count;
  r.pair_distribution.resize(n_bins);
  r.u_x.resize(n_bins);
  r.u_y.resize(n_bins);
  r.u_x_error.resize(n_bins);
  r.u_y_error.resize(n_bins);
  r.mean_x.resize(n_bins);
  r.mean_y.resize(n_bins);
  r.mean_x_error.resize(n_bins);
  r.mean_y_error.resize(n_bins);

  std::vector<double> centres(frames);
  std::vector<double> series_x(frames);
  std::vector<double> series_y(frames);
  std::vector<double> series_n(frames);
  for (std::size_t f = 0; f < frames; ++f) centres[f] = sums_[f].centres;
  const auto error_of = [&ranges](std::span<const double> num, std::span<const double> den) {
    return ranges.size() < 2 ? nan : block_ratio(num, den, ranges).error;
  };
  const double norm = all.centres * grid_.bin * grid_.bin * all.density;
  for (std::size_t b = 0; b < n_bins; ++b) {
    for (std::size_t f = 0; f < frames; ++f) {
      series_x[f] = sums_[f].sum_x[b];
      series_y[f] = sums_[f].sum_y[b];
      series_n[f] = sums_[f].count[b];
    }
    const bool any_centre = all.centres > 0.0;
    r.pair_distribution[b] = norm > 0.0 ? all.count[b] / norm : nan;
    r.u_x[b] = any_centre ? all.sum_x[b] / all.centres : nan;
    r.u_y[b] = any_centre ? all.sum_y[b] / all.centres : nan;
    r.u_x_error[b] = any_centre ? error_of(series_x, centres) : nan;
    r.u_y_error[b] = any_centre ? error_of(series_y, centres) : nan;
    const bool found = all.count[b] > 0.0;
    r.mean_x[b] = found ? all.sum_x[b] / all.count[b] : nan;
    r.mean_y[b] = found ? all.sum_y[b] / all.count[b] : nan;
    // A block without any neighbour in this bin has no ratio: no error bar then.
    const bool every_block_found = found && every_block_has(series_n, ranges);
    r.mean_x_error[b] = every_block_found ? error_of(series_x, series_n) : nan;
    r.mean_y_error[b] = every_block_found ? error_of(series_y, series_n) : nan;
  }

  std::vector<double> own_x(frames);
  std::vector<double> own_y(frames);
  for (std::size_t f = 0; f < frames; ++f) {
    own_x[f] = sums_[f].origin_x;
    own_y[f] = sums_[f].origin_y;
  }
  if (all.centres > 0.0) {
    r.origin = {all.origin_x / all.centres, error_of(own_x, centres), blocks};
    r.origin_perpendicular = {all.origin_y / all.centres, error_of(own_y, centres), blocks};
  } else {
    r.origin = {nan, nan, blocks};
    r.origin_perpendicular = {nan, nan, blocks};
  }

  locate_longest(r);
  return r;
}

}  // namespace gran::analysis
