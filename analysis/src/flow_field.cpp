#include "gran/analysis/flow_field.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <span>
#include <stdexcept>
#include <string>

namespace gran::analysis {
namespace {

constexpr double nan = std::numeric_limits<double>::quiet_NaN();

std::string number(double value) {
  std::string text = std::to_string(value);
  text.erase(text.find_last_not_of('0') + 1);
  if (!text.empty() && text.back() == '.') text.pop_back();
  return text;
}

Eigen::Vector2d mean_velocity(const formats::Frame& frame) {
  Eigen::Vector2d sum = Eigen::Vector2d::Zero();
  for (const auto& v : frame.velocity) sum += v;
  return frame.velocity.empty() ? sum : Eigen::Vector2d(sum / static_cast<double>(frame.size()));
}

/// Positions and velocities of one frame sorted into square-ish cells (a cell list), so the
/// neighbours of a point are found by visiting a fixed set of nearby cells.
class CellList {
 public:
  CellList(const formats::Frame& frame, const Eigen::Vector2d& velocity_offset, double cell_target)
      : box_(frame.box) {
    cells_x_ = std::max(1, static_cast<int>(std::floor(box_.x() / cell_target)));
    cells_y_ = std::max(1, static_cast<int>(std::floor(box_.y() / cell_target)));
    width_ = {box_.x() / cells_x_, box_.y() / cells_y_};
    const std::size_t n = frame.size();
    std::vector<std::size_t> cell_of(n);
    start_.assign(static_cast<std::size_t>(cells_x_) * static_cast<std::size_t>(cells_y_) + 1, 0);
    for (std::size_t j = 0; j < n; ++j) {
      cell_of[j] = cell_index(wrap(frame.position[j]));
      ++start_[cell_of[j] + 1];
    }
    for (std::size_t c = 1; c < start_.size(); ++c) start_[c] += start_[c - 1];
    std::vector<std::size_t> fill(start_.begin(), start_.end() - 1);
    x_.resize(n);
    y_.resize(n);
    vx_.resize(n);
    vy_.resize(n);
    index_.resize(n);
    for (std::size_t j = 0; j < n; ++j) {
      const std::size_t slot = fill[cell_of[j]]++;
      const Eigen::Vector2d p = wrap(frame.position[j]);
      const Eigen::Vector2d v = frame.velocity[j] - velocity_offset;
      x_[slot] = p.x();
      y_[slot] = p.y();
      vx_[slot] = v.x();
      vy_[slot] = v.y();
      index_[slot] = j;
    }
  }

  [[nodiscard]] Eigen::Vector2d wrap(const Eigen::Vector2d& p) const {
    Eigen::Vector2d w{p.x() - box_.x() * std::floor(p.x() / box_.x()),
                      p.y() - box_.y() * std::floor(p.y() / box_.y())};
    // floor() can leave exactly L after rounding a tiny negative coordinate.
    if (w.x() >= box_.x()) w.x() = 0.0;
    if (w.y() >= box_.y()) w.y() = 0.0;
    return w;
  }

  [[nodiscard]] int cell_x(double x) const {
    return std::min(cells_x_ - 1, static_cast<int>(x / width_.x()));
  }
  [[nodiscard]] int cell_y(double y) const {
    return std::min(cells_y_ - 1, static_cast<int>(y / width_.y()));
  }
  [[nodiscard]] std::size_t cell_index(const Eigen::Vector2d& wrapped) const {
    return static_cast<std::size_t>(cell_y(wrapped.y())) * static_cast<std::size_t>(cells_x_) +
           static_cast<std::size_t>(cell_x(wrapped.x()));
  }

  int cells_x_ = 1;
  int cells_y_ = 1;
  Eigen::Vector2d box_;
  Eigen::Vector2d width_;
  std::vector<std::size_t> start_;  ///< particles of cell c are slots start_[c] .. start_[c+1)
  std::vector<double> x_, y_, vx_, vy_;
  std::vector<std::size_t> index_;  ///< original particle index of each slot
};

struct CellOffset {
  int dx;
  int dy;
};

/// Cell offsets whose cells can hold a point within `reach` of some point in the home cell.
std::vector<CellOffset> offsets_within(const CellList& cells, double reach) {
  const int mx = static_cast<int>(std::ceil(reach / cells.width_.x()));
  const int my = static_cast<int>(std::ceil(reach / cells.width_.y()));
  std::vector<CellOffset> offsets;
  for (int dy = -my; dy <= my; ++dy) {
    for (int dx = -mx; dx <= mx; ++dx) {
      const double gap_x = std::max(0, std::abs(dx) - 1) * cells.width_.x();
      const double gap_y = std::max(0, std::abs(dy) - 1) * cells.width_.y();
      if (gap_x * gap_x + gap_y * gap_y < reach * reach) offsets.push_back({dx, dy});
    }
  }
  return offsets;
}

void check_frame(const formats::Frame& frame, const char* which) {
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

FlowField::FlowField(const FlowFieldOptions& options) : options_(options) {
  if (!(options.extent > 0.0) || !std::isfinite(options.extent)) {
    throw std::invalid_argument("--extent: expected a positive half-width in sigma, found " +
                                number(options.extent));
  }
  if (!(options.bin > 0.0) || !std::isfinite(options.bin)) {
    throw std::invalid_argument("--bin: expected a positive bin size in sigma, found " +
                                number(options.bin));
  }
  if (options.bin > options.extent) {
    throw std::invalid_argument("--bin " + number(options.bin) +
                                ": expected at most the --extent " + number(options.extent));
  }
  const double half_bins = std::floor(options.extent / options.bin * (1.0 + 1e-12));
  if (half_bins > 2000.0) {
    throw std::invalid_argument(
        "--extent / --bin: at most 2000 bins on each side of the origin, "
        "found " +
        number(half_bins));
  }
  grid_.bin = options.bin;
  grid_.half_bins = static_cast<int>(half_bins);
}

void FlowField::accumulate(const formats::Frame& frame) {
  accumulate(frame, frame);
}

void FlowField::accumulate(const formats::Frame& origin, const formats::Frame& later) {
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
  const double reach = grid_.half_width() * std::sqrt(2.0);
  const double shorter = origin.box.minCoeff();
  if (!(reach < 0.5 * shorter)) {
    throw std::invalid_argument(
        "--extent " + number(options_.extent) + ": the grid's half-diagonal " + number(reach) +
        " sigma must be below half the box edge, " + number(0.5 * shorter) + " sigma");
  }

  const Eigen::Vector2d origin_mean =
      options_.subtract_mean_velocity ? mean_velocity(origin) : Eigen::Vector2d::Zero();
  const Eigen::Vector2d later_mean =
      options_.subtract_mean_velocity ? mean_velocity(later) : Eigen::Vector2d::Zero();
  const CellList cells(later, later_mean, std::max(1.0, reach / 4.0));
  const std::vector<CellOffset> offsets = offsets_within(cells, reach);

  // A direction needs a speed clearly above the rounding of the mean subtraction, which scales
  // with the lab-frame rms speed.
  double square_sum = 0.0;
  for (const auto& v : origin.velocity) square_sum += v.squaredNorm();
  const double rms =
      std::sqrt(square_sum / std::max<double>(1.0, static_cast<double>(origin.size())));
  const double min_speed = 1e-9 * rms;

  const std::size_t n_bins = grid_.bins();
  FlowFieldSums sums;
  sums.sum_x.assign(n_bins, 0.0);
  sums.sum_y.assign(n_bins, 0.0);
  sums.count.assign(n_bins, 0.0);
  sums.density = static_cast<double>(origin.size() - std::min<std::size_t>(origin.size(), 1)) /
                 (origin.box.x() * origin.box.y());

  const int side = grid_.side();
  const double inv_bin = 1.0 / grid_.bin;
  const double bin_shift = grid_.half_bins + 0.5;  // maps rotated x = -half_width to 0
  const double side_d = side;
  double* sum_x = sums.sum_x.data();
  double* sum_y = sums.sum_y.data();
  double* count = sums.count.data();

  for (std::size_t i = 0; i < origin.size(); ++i) {
    const Eigen::Vector2d v = origin.velocity[i] - origin_mean;
    const double speed = v.norm();
    if (!(speed > min_speed)) {
      sums.skipped += 1.0;
      continue;
    }
    // Clockwise rotation by theta_i: (x, y) -> (c x + s y, -s x + c y) takes v_i to +x.
    const double c = v.x() / speed;
    const double s = v.y() / speed;
    sums.centres += 1.0;
    const Eigen::Vector2d own = later.velocity[i] - later_mean;
    sums.origin_x += c * own.x() + s * own.y();
    sums.origin_y += c * own.y() - s * own.x();

    const Eigen::Vector2d home = cells.wrap(origin.position[i]);
    const int hx = cells.cell_x(home.x());
    const int hy = cells.cell_y(home.y());
    for (const CellOffset& offset : offsets) {
      const int tx = hx + offset.dx;
      const int ty = hy + offset.dy;
      const int wx = ((tx % cells.cells_x_) + cells.cells_x_) % cells.cells_x_;
      const int wy = ((ty % cells.cells_y_) + cells.cells_y_) % cells.cells_y_;
      // The periodic image of the target cell that lies next to the home cell.
      const double shift_x = static_cast<double>((tx - wx) / cells.cells_x_) * cells.box_.x();
      const double shift_y = static_cast<double>((ty - wy) / cells.cells_y_) * cells.box_.y();
      const double base_x = shift_x - home.x();
      const double base_y = shift_y - home.y();
      const std::size_t cell =
          static_cast<std::size_t>(wy) * static_cast<std::size_t>(cells.cells_x_) +
          static_cast<std::size_t>(wx);
      for (std::size_t slot = cells.start_[cell]; slot < cells.start_[cell + 1]; ++slot) {
        const double dx = cells.x_[slot] + base_x;
        const double dy = cells.y_[slot] + base_y;
        const double fx = (c * dx + s * dy) * inv_bin + bin_shift;
        const double fy = (c * dy - s * dx) * inv_bin + bin_shift;
        if (!(fx >= 0.0 && fx < side_d && fy >= 0.0 && fy < side_d)) continue;
        if (cells.index_[slot] == i) continue;
        const std::size_t bin =
            static_cast<std::size_t>(static_cast<int>(fy) * side + static_cast<int>(fx));
        const double vx = cells.vx_[slot];
        const double vy = cells.vy_[slot];
        sum_x[bin] += c * vx + s * vy;
        sum_y[bin] += c * vy - s * vx;
        count[bin] += 1.0;
      }
    }
  }
  sums_.push_back(std::move(sums));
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
  const std::size_t blocks = std::max<std::size_t>(1, std::min(error_blocks, frames));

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
  const auto error_of = [blocks](std::span<const double> num, std::span<const double> den) {
    return blocks < 2 ? nan : block_ratio(num, den, blocks).error;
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
    bool every_block_found = found;
    if (found && blocks >= 2) {
      const std::size_t length = frames / blocks;
      for (std::size_t k = 0; k < blocks && every_block_found; ++k) {
        double in_block = 0.0;
        for (std::size_t f = k * length; f < (k + 1) * length; ++f) in_block += series_n[f];
        every_block_found = in_block > 0.0;
      }
    }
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

  r.longest = nan;
  r.longest_error = nan;
  for (std::size_t b = 0; b < n_bins; ++b) {
    if (b == grid_.origin_index()) continue;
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
  return r;
}

}  // namespace gran::analysis
