#include "gran/analysis/flow_field.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <span>
#include <stdexcept>
#include <string>
#include <thread>

#include "number_text.hpp"

namespace gran::analysis {
namespace {

constexpr double nan = std::numeric_limits<double>::quiet_NaN();

using detail::number_text;

Eigen::Vector2d mean_velocity(const FrameView& frame) {
  Eigen::Vector2d sum = Eigen::Vector2d::Zero();
  for (const auto& v : frame.velocity) sum += v;
  return frame.velocity.empty() ? sum : Eigen::Vector2d(sum / static_cast<double>(frame.size()));
}

/// One particle as the hot loop reads it: wrapped position, sigma, and velocity, v0.
struct Slot {
  double x, y, vx, vy;
};

/// Positions and velocities of one frame sorted into square-ish cells (a cell list), so the
/// neighbours of a point are found by visiting a fixed set of nearby cells.
class CellList {
 public:
  CellList(const FrameView& frame, const Eigen::Vector2d& velocity_offset, double cell_target)
      : box_(frame.box) {
    const std::size_t n = frame.size();
    // At most 2 sqrt(N) cells a side: wider cells find the same neighbours, and a vast box
    // cannot ask for more cells than 4 N or overflow the int count.
    const double max_cells = std::max(1.0, std::floor(2.0 * std::sqrt(static_cast<double>(n))));
    cells_x_ = static_cast<int>(std::clamp(std::floor(box_.x() / cell_target), 1.0, max_cells));
    cells_y_ = static_cast<int>(std::clamp(std::floor(box_.y() / cell_target), 1.0, max_cells));
    width_ = {box_.x() / cells_x_, box_.y() / cells_y_};
    std::vector<std::size_t> cell_of(n);
    start_.assign(static_cast<std::size_t>(cells_x_) * static_cast<std::size_t>(cells_y_) + 1, 0);
    for (std::size_t j = 0; j < n; ++j) {
      cell_of[j] = cell_index(wrap(frame.position[j]));
      ++start_[cell_of[j] + 1];
    }
    for (std::size_t c = 1; c < start_.size(); ++c) start_[c] += start_[c - 1];
    std::vector<std::size_t> fill(start_.begin(), start_.end() - 1);
    slots_.resize(n);
    index_.resize(n);
    for (std::size_t j = 0; j < n; ++j) {
      const std::size_t slot = fill[cell_of[j]]++;
      const Eigen::Vector2d p = wrap(frame.position[j]);
      const Eigen::Vector2d v = frame.velocity[j] - velocity_offset;
      slots_[slot] = {p.x(), p.y(), v.x(), v.y()};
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
  std::vector<Slot> slots_;         ///< position (wrapped) and velocity, in cell order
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

/// What one thread accumulates.
struct Partial {
  std::vector<double> binned;  ///< interleaved sum_x, sum_y, count per bin, then 8 miss bins
  double centres = 0.0;
  double skipped = 0.0;
  double origin_x = 0.0;
  double origin_y = 0.0;
};

/// The inner loops: bins every neighbour of one centre.
struct HotLoop {
  const CellList& cells;
  const std::vector<CellOffset>& offsets;
  double half_width;  ///< sigma
  double inv_bin;     ///< 1 / sigma
  double bin_shift;
  int side;
  std::ptrdiff_t outside;  ///< first of the eight miss bins

  /// The centre `self` at `home`, in cell (hx, hy), rotated by (c, s).
  void centre(const Eigen::Vector2d& home, int hx, int hy, std::size_t self, double c, double s,
              double* binned) const {
    const double side_d = side;
    // A cell can only hold neighbours inside the rotated grid if its centre, rotated, lies within
    // the grid's half-width plus the cell's half-extent along the rotated axes.
    const double cell_reach_x =
        0.5 * (cells.width_.x() * std::abs(c) + cells.width_.y() * std::abs(s));
    const double cell_reach_y =
        0.5 * (cells.width_.x() * std::abs(s) + cells.width_.y() * std::abs(c));
    const double limit_x = half_width + cell_reach_x;
    const double limit_y = half_width + cell_reach_y;
    const double home_dx = (hx + 0.5) * cells.width_.x() - home.x();
    const double home_dy = (hy + 0.5) * cells.width_.y() - home.y();
    for (const CellOffset& offset : offsets) {
      const double cx = home_dx + offset.dx * cells.width_.x();
      const double cy = home_dy + offset.dy * cells.width_.y();
      if (std::abs(c * cx + s * cy) > limit_x || std::abs(c * cy - s * cx) > limit_y) continue;
      const int tx = hx + offset.dx;
      const int ty = hy + offset.dy;
      const int wx = ((tx % cells.cells_x_) + cells.cells_x_) % cells.cells_x_;
      const int wy = ((ty % cells.cells_y_) + cells.cells_y_) % cells.cells_y_;
      // The periodic image of the target cell that lies next to the home cell.
      const double base_x =
          static_cast<double>((tx - wx) / cells.cells_x_) * cells.box_.x() - home.x();
      const double base_y =
          static_cast<double>((ty - wy) / cells.cells_y_) * cells.box_.y() - home.y();
      const std::size_t cell =
          static_cast<std::size_t>(wy) * static_cast<std::size_t>(cells.cells_x_) +
          static_cast<std::size_t>(wx);
      const std::size_t last = cells.start_[cell + 1];
      for (std::size_t slot = cells.start_[cell]; slot < last; ++slot) {
        const Slot& p = cells.slots_[slot];
        const double dx = p.x + base_x;
        const double dy = p.y + base_y;
        const double fx = (c * dx + s * dy) * inv_bin + bin_shift;
        const double fy = (c * dy - s * dx) * inv_bin + bin_shift;
        const bool inside = (fx >= 0.0) & (fx < side_d) & (fy >= 0.0) & (fy < side_d) &
                            (cells.index_[slot] != self);
        // fx, fy are bounded by the box size, so the conversions are defined even when outside.
        const std::ptrdiff_t bin =
            inside ? static_cast<std::ptrdiff_t>(static_cast<int>(fy) * side + static_cast<int>(fx))
                   : outside + static_cast<std::ptrdiff_t>(slot & 7);
        double* target = binned + 3 * bin;
        target[0] += c * p.vx + s * p.vy;
        target[1] += c * p.vy - s * p.vx;
        target[2] += 1.0;
      }
    }
  }
};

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

void FlowField::accumulate(const FrameView& origin, const FrameView& later) {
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
  const double reach = grid_.half_width() * std::sqrt(2.0);
  const double shorter = origin.box.minCoeff();

  const Eigen::Vector2d origin_mean =
      options_.subtract_mean_velocity ? mean_velocity(origin) : Eigen::Vector2d::Zero();
  const Eigen::Vector2d later_mean =
      options_.subtract_mean_velocity ? mean_velocity(later) : Eigen::Vector2d::Zero();
  // Cells of about 2.5 sigma: small enough that the cells cut to the rotated grid hold few
  // pairs outside it, large enough that the per-cell overhead stays small.
  const double cell_target = std::min(0.25 * shorter, std::max(1.0, std::min(2.5, reach / 4.0)));
  const CellList cells(later, later_mean, cell_target);
  const std::vector<CellOffset> offsets = offsets_within(cells, reach);

  // A direction needs a speed clearly above the rounding of the mean subtraction, which scales
  // with the lab-frame rms speed.
  double square_sum = 0.0;
  for (const auto& v : origin.velocity) square_sum += v.squaredNorm();
  const double rms =
      std::sqrt(square_sum / std::max<double>(1.0, static_cast<double>(origin.size())));
  const double min_speed = 1e-9 * rms;

  const std::size_t n_bins = grid_.bins();
  // Centres in cell order, so consecutive centres read the same neighbour cells.
  const CellList centres(origin, origin_mean, cell_target);
  const auto scan = [&](std::size_t first_cell, std::size_t last_cell, Partial& part) {
    // Interleaved (sum_x, sum_y, count) per bin plus eight bins that take the pairs outside the
    // grid, so the hot loop needs no unpredictable branch (eight, taken in turn, so that
    // consecutive misses do not wait for each other's stores).
    part.binned.assign(3 * (n_bins + 8), 0.0);
    const HotLoop loop{cells,
                       offsets,
                       grid_.half_width(),
                       1.0 / grid_.bin,
                       grid_.half_bins + 0.5,  // maps rotated x = -half_width to 0
                       grid_.side(),
                       static_cast<std::ptrdiff_t>(n_bins)};
    for (std::size_t home_cell = first_cell; home_cell < last_cell; ++home_cell) {
      // Same box and cell size: the home cell is the same in both cell lists.
      const int hx = static_cast<int>(home_cell % static_cast<std::size_t>(centres.cells_x_));
      const int hy = static_cast<int>(home_cell / static_cast<std::size_t>(centres.cells_x_));
      for (std::size_t c_slot = centres.start_[home_cell]; c_slot < centres.start_[home_cell + 1];
           ++c_slot) {
        const Slot& centre = centres.slots_[c_slot];
        const std::size_t i = centres.index_[c_slot];
        const double speed = std::hypot(centre.vx, centre.vy);
        if (!(speed > min_speed)) {
          part.skipped += 1.0;
          continue;
        }
        // Clockwise rotation by theta_i: (x, y) -> (c x + s y, -s x + c y) takes v_i to +x.
        const double c = centre.vx / speed;
        const double s = centre.vy / speed;
        part.centres += 1.0;
        const Eigen::Vector2d own = later.velocity[i] - later_mean;
        part.origin_x += c * own.x() + s * own.y();
        part.origin_y += c * own.y() - s * own.x();
        loop.centre({centre.x, centre.y}, hx, hy, i, c, s, part.binned.data());
      }
    }
  };

  // Threads take contiguous bands of home cells, each with its own sums.
  const std::size_t n_cells = centres.start_.size() - 1;
  const std::size_t threads = std::max<std::size_t>(1, std::min(options_.threads, n_cells));
  std::vector<Partial> parts(threads);
  {
    std::vector<std::jthread> workers;
    for (std::size_t t = 1; t < threads; ++t) {
      workers.emplace_back(scan, n_cells * t / threads, n_cells * (t + 1) / threads,
                           std::ref(parts[t]));
    }
    scan(0, n_cells / threads, parts[0]);
  }  // joins

  FlowFieldSums sums;
  sums.density = static_cast<double>(origin.size() - std::min<std::size_t>(origin.size(), 1)) /
                 (origin.box.x() * origin.box.y());
  sums.sum_x.assign(n_bins, 0.0);
  sums.sum_y.assign(n_bins, 0.0);
  sums.count.assign(n_bins, 0.0);
  for (const Partial& part : parts) {
    for (std::size_t b = 0; b < n_bins; ++b) {
      sums.sum_x[b] += part.binned[3 * b];
      sums.sum_y[b] += part.binned[3 * b + 1];
      sums.count[b] += part.binned[3 * b + 2];
    }
    sums.centres += part.centres;
    sums.skipped += part.skipped;
    sums.origin_x += part.origin_x;
    sums.origin_y += part.origin_y;
  }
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
