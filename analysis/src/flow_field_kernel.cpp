#include "flow_field_kernel.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <condition_variable>
#include <cstdint>
#include <cstdlib>
#include <mutex>
#include <thread>
#include <vector>

namespace gran::analysis::detail {
namespace {

Eigen::Vector2d mean_velocity(const FrameView& frame) {
  Eigen::Vector2d sum = Eigen::Vector2d::Zero();
  for (const auto& v : frame.velocity) sum += v;
  return frame.velocity.empty() ? sum : Eigen::Vector2d(sum / static_cast<double>(frame.size()));
}

/// Positions and velocities of one frame sorted into a grid of cells, rows of cells one after
/// another, so that the particles of a run of cells along a row are one run of slots.
class CellList {
 public:
  /// Sorts `frame`, its positions moved by `position_offset` and its velocities by
  /// -`velocity_offset`, into cells of about `width` (column width, row height), sigma, reusing
  /// the storage of the previous call.
  void assign(const FrameView& frame, const Eigen::Vector2d& velocity_offset,
              const Eigen::Vector2d& width,
              const Eigen::Vector2d& position_offset = Eigen::Vector2d::Zero()) {
    box_ = frame.box;
    const std::size_t n = frame.size();
    // At most 2 sqrt(N) rows and 8 N cells: wider cells find the same neighbours, and a vast box
    // cannot ask for more cells than that or overflow the int count.
    const double max_rows = std::max(1.0, std::floor(2.0 * std::sqrt(static_cast<double>(n))));
    rows_ = static_cast<int>(std::clamp(std::floor(box_.y() / width.y()), 1.0, max_rows));
    const double max_columns = std::clamp(std::floor(8.0 * static_cast<double>(n) / rows_), 1.0,
                                          static_cast<double>(1 << 30) / rows_);
    columns_ = static_cast<int>(std::clamp(std::floor(box_.x() / width.x()), 1.0, max_columns));
    width_ = {box_.x() / columns_, box_.y() / rows_};
    const std::size_t n_cells =
        static_cast<std::size_t>(columns_) * static_cast<std::size_t>(rows_);
    start_.assign(n_cells + 1, 0);
    for (std::size_t j = 0; j < n; ++j) {
      ++start_[cell_index(wrap(frame.position[j] + position_offset)) + 1];
    }
    for (std::size_t c = 1; c < start_.size(); ++c) start_[c] += start_[c - 1];
    fill_.assign(start_.begin(), start_.end() - 1);
    for (std::vector<double>* column : {&x_, &y_, &vx_, &vy_}) column->resize(n + padding);
    index_.resize(n);
    slot_of_.resize(n);
    for (std::size_t j = 0; j < n; ++j) {
      const Eigen::Vector2d p = wrap(frame.position[j] + position_offset);
      const std::size_t slot = fill_[cell_index(p)]++;
      const Eigen::Vector2d v = frame.velocity[j] - velocity_offset;
      x_[slot] = p.x();
      y_[slot] = p.y();
      vx_[slot] = v.x();
      vy_[slot] = v.y();
      index_[slot] = j;
      slot_of_[j] = slot;
    }
    for (std::vector<double>* column : {&x_, &y_, &vx_, &vy_}) {
      std::fill(column->begin() + static_cast<std::ptrdiff_t>(n), column->end(), 0.0);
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

  [[nodiscard]] std::size_t cell_index(const Eigen::Vector2d& wrapped) const {
    const int column = std::min(columns_ - 1, static_cast<int>(wrapped.x() / width_.x()));
    const int row = std::min(rows_ - 1, static_cast<int>(wrapped.y() / width_.y()));
    return static_cast<std::size_t>(row) * static_cast<std::size_t>(columns_) +
           static_cast<std::size_t>(column);
  }

  /// Slots past the last particle (zero), so that a loop over whole vectors of up to eight
  /// doubles may read past the end of a run.
  static constexpr std::size_t padding = 7;

  int columns_ = 1;
  int rows_ = 1;
  Eigen::Vector2d box_;
  Eigen::Vector2d width_;             ///< column width, row height, sigma
  std::vector<std::size_t> start_;    ///< particles of cell c are slots start_[c] .. start_[c+1)
  std::vector<double> x_, y_;         ///< position (wrapped), sigma, in cell order
  std::vector<double> vx_, vy_;       ///< velocity, v0, in cell order
  std::vector<std::size_t> index_;    ///< original particle index of each slot
  std::vector<std::size_t> slot_of_;  ///< slot of each original particle index

 private:
  std::vector<std::size_t> fill_;  ///< next free slot of each cell while sorting
};

/// One run of slots, seen from the periodic image that puts slot k at (x + base_x, y + base_y)
/// relative to the centre.
struct Run {
  std::size_t begin, end;
  double base_x, base_y;
};

/// A worker's buffers for the neighbours of one centre, reused from centre to centre.
struct Scratch {
  std::vector<Run> runs;
  std::vector<std::int32_t> bin;
  std::vector<double> along;   ///< rotated neighbour velocity, x, v0
  std::vector<double> across;  ///< same, y
};

/// `index` wrapped into 0..count-1; returns how many periods it was shifted by.
int wrap_index(int& index, int count) {
  int image = 0;
  for (; index < 0; index += count) --image;
  for (; index >= count; index -= count) ++image;
  return image;
}

/// Bins the neighbours of one centre into interleaved (sum_x, sum_y, count) sums per bin, then
/// eight bins that take the pairs outside the grid, so the pair loop needs no unpredictable
/// branch (eight, taken in turn, so that consecutive misses do not wait for each other's
/// stores).
struct Binner {
  const CellList& cells;
  double half_width;  ///< H, sigma
  double inv_bin;     ///< 1 / sigma
  double bin_shift;   ///< maps rotated x = -H to 0
  int side;
  std::int32_t outside;  ///< first of the eight miss bins
  double margin;         ///< sigma: widens every run past the rounding of the positions

  /// The centre at `home` (wrapped), rotated by (c, s), whose own slot in `cells` is `self`.
  void centre(const Eigen::Vector2d& home, std::size_t self, double c, double s, Scratch& scratch,
              double* binned) const {
    collect_runs(home, c, s, scratch.runs);
    std::size_t room = 0;
    for (const Run& run : scratch.runs) room += padded(run.end - run.begin);
    if (scratch.bin.size() < room) {
      scratch.bin.resize(room);
      scratch.along.resize(room);
      scratch.across.resize(room);
    }
    std::size_t filled = 0;
    for (const Run& run : scratch.runs) {
      rotate(run, c, s, scratch.bin.data() + filled, scratch.along.data() + filled,
             scratch.across.data() + filled);
      const std::size_t length = run.end - run.begin;
      if (self - run.begin < length) scratch.bin[filled + self - run.begin] = outside;
      filled += length;
    }
    for (std::size_t k = 0; k < filled; ++k) {
      double* target = binned + 3 * static_cast<std::size_t>(scratch.bin[k]);
      target[0] += scratch.along[k];
      target[1] += scratch.across[k];
      target[2] += 1.0;
    }
  }

  /// Lengths rounded up to whole vectors (CellList pads its columns to match), so the
  /// vectorised loop in rotate() has no scalar remainder.
  static std::size_t padded(std::size_t length) {
    return (length + CellList::padding) & ~CellList::padding;
  }

  /// Row of cells by row, the runs of cells that meet the rotated grid.
  void collect_runs(const Eigen::Vector2d& home, double c, double s, std::vector<Run>& runs) const {
    runs.clear();
    // The rotated grid is a square with corners right (reach, q), top (-q, reach), left
    // (-reach, -q) and bottom (q, -reach) about the centre. Its right edge rises from the
    // bottom corner to the right one, then falls to the top one; a slope is only used where
    // its denominator is positive.
    const double reach = half_width * (std::abs(c) + std::abs(s));
    const double q = half_width * (s * std::copysign(1.0, c) - c * std::copysign(1.0, s));
    const double rise = (reach - q) / (q + reach);
    const double fall = (reach + q) / (reach - q);
    // The largest x of the square between heights y0 <= y1 (both within +-reach).
    const auto right_edge = [reach, q, rise, fall](double y0, double y1) {
      if (y1 < q) return q + rise * (y1 + reach);
      if (y0 > q) return reach - fall * (y0 - q);
      return reach;
    };
    const double height = cells.width_.y();
    const double width = cells.width_.x();
    const int first_row = static_cast<int>(std::floor((home.y() - reach - margin) / height));
    const int last_row = static_cast<int>(std::floor((home.y() + reach + margin) / height));
    for (int row = first_row; row <= last_row; ++row) {
      const double y0 = std::max(-reach, row * height - home.y() - margin);
      const double y1 = std::min(reach, (row + 1) * height - home.y() + margin);
      if (y0 > y1) continue;
      // The square is symmetric about the centre: its smallest x there is minus the largest
      // x between -y1 and -y0.
      int first_column =
          static_cast<int>(std::floor((home.x() - right_edge(-y1, -y0) - margin) / width));
      const int last_column =
          static_cast<int>(std::floor((home.x() + right_edge(y0, y1) + margin) / width));
      int wrapped_row = row;
      const double base_y = wrap_index(wrapped_row, cells.rows_) * cells.box_.y() - home.y();
      const std::size_t row_start =
          static_cast<std::size_t>(wrapped_row) * static_cast<std::size_t>(cells.columns_);
      // The columns in pieces that each lie within one periodic image of the row.
      while (first_column <= last_column) {
        int from = first_column;
        const int image = wrap_index(from, cells.columns_);
        const int to = std::min(cells.columns_ - 1, from + (last_column - first_column));
        runs.push_back({cells.start_[row_start + static_cast<std::size_t>(from)],
                        cells.start_[row_start + static_cast<std::size_t>(to) + 1],
                        image * cells.box_.x() - home.x(), base_y});
        first_column += to - from + 1;
      }
    }
  }

  /// The bin (or a miss bin) and the rotated velocity of every slot of `run`, and of the few
  /// slots after it up to the padded length (overwritten by the next run, or never read).
  void rotate(const Run& run, double c, double s, std::int32_t* __restrict bin,
              double* __restrict along, double* __restrict across) const {
    const double scale = inv_bin;
    const double shift = bin_shift;
    const double side_d = side;
    const std::int32_t n_side = side;
    const std::int32_t miss = outside;
    const double base_x = run.base_x;
    const double base_y = run.base_y;
    const double* __restrict x = cells.x_.data() + run.begin;
    const double* __restrict y = cells.y_.data() + run.begin;
    const double* __restrict vx = cells.vx_.data() + run.begin;
    const double* __restrict vy = cells.vy_.data() + run.begin;
    const std::size_t length = padded(run.end - run.begin);
    for (std::size_t k = 0; k < length; ++k) {
      const double dx = x[k] + base_x;
      const double dy = y[k] + base_y;
      const double fx = (c * dx + s * dy) * scale + shift;
      const double fy = (c * dy - s * dx) * scale + shift;
      const bool inside = (fx >= 0.0) & (fx < side_d) & (fy >= 0.0) & (fy < side_d);
      // Zero outside the grid, so that the conversions are defined for any slot (those past
      // the run too).
      const std::int32_t hit = static_cast<std::int32_t>(inside ? fy : 0.0) * n_side +
                               static_cast<std::int32_t>(inside ? fx : 0.0);
      bin[k] = inside ? hit : miss + static_cast<std::int32_t>(k & 7);
      along[k] = c * vx[k] + s * vy[k];
      across[k] = c * vy[k] - s * vx[k];
    }
  }
};

/// The sums of one piece of the centres.
struct Piece {
  std::vector<double> binned;  ///< as Binner fills it
  double centres = 0.0;
  double skipped = 0.0;
  double origin_x = 0.0;
  double origin_y = 0.0;
  Scratch scratch;  ///< the worker's, kept from piece to piece
};

/// What flow_field_sums() keeps from one call to the next on the same thread: a run over many
/// frames then neither allocates nor pages in its cell lists and sums again for each frame.
struct Buffers {
  CellList later_cells;
  CellList origin_cells;  ///< unused at equal times
  std::vector<Piece> workers;
};

}  // namespace

FlowFieldSums flow_field_sums(const FrameView& origin, const FrameView& later, const FlowGrid& grid,
                              bool subtract_mean_velocity, std::size_t threads,
                              const Eigen::Vector2d& displacement) {
  const Eigen::Vector2d origin_mean =
      subtract_mean_velocity ? mean_velocity(origin) : Eigen::Vector2d::Zero();
  const Eigen::Vector2d later_mean =
      subtract_mean_velocity ? mean_velocity(later) : Eigen::Vector2d::Zero();
  // Rows of two mean spacings: taller rows cost fewer runs per centre, lower ones hold fewer
  // pairs outside the grid. Narrow columns: a run's ends cut close to the grid at no cost.
  const double area = later.box.x() * later.box.y();
  const double spacing = std::sqrt(area / std::max(1.0, static_cast<double>(later.size())));
  const Eigen::Vector2d cell_width{0.5 * spacing, 2.0 * spacing};
  thread_local Buffers buffers;
  buffers.later_cells.assign(later, later_mean, cell_width);
  const CellList& cells = buffers.later_cells;
  // Centres in the same cell order, so consecutive centres read the same rows of cells: the
  // same list at equal times.
  const bool same_frame = origin.position.data() == later.position.data() &&
                          origin.velocity.data() == later.velocity.data() &&
                          origin.size() == later.size() && origin.box == later.box &&
                          displacement.isZero(0.0);
  // The centres move with the centre of mass, x_j(t') - x_i(t) - displacement being the
  // separation in its frame.
  if (!same_frame) buffers.origin_cells.assign(origin, origin_mean, cell_width, displacement);
  const CellList& centres = same_frame ? cells : buffers.origin_cells;

  // A direction needs a speed clearly above the rounding of the mean subtraction, which scales
  // with the lab-frame rms speed.
  double square_sum = 0.0;
  for (const auto& v : origin.velocity) square_sum += v.squaredNorm();
  const double rms =
      std::sqrt(square_sum / std::max<double>(1.0, static_cast<double>(origin.size())));
  const double min_speed = 1e-9 * rms;

  const std::size_t n_bins = grid.bins();
  const Binner binner{cells,
                      grid.half_width(),
                      1.0 / grid.bin,
                      grid.half_bins + 0.5,
                      grid.side(),
                      static_cast<std::int32_t>(n_bins),
                      1e-9 * (later.box.x() + later.box.y())};
  const auto scan = [&](std::size_t first_slot, std::size_t last_slot, Piece& piece) {
    std::fill(piece.binned.begin(), piece.binned.end(), 0.0);
    piece.centres = piece.skipped = piece.origin_x = piece.origin_y = 0.0;
    for (std::size_t c_slot = first_slot; c_slot < last_slot; ++c_slot) {
      const std::size_t i = centres.index_[c_slot];
      const double speed = std::hypot(centres.vx_[c_slot], centres.vy_[c_slot]);
      if (!(speed > min_speed)) {
        piece.skipped += 1.0;
        continue;
      }
      // Clockwise rotation by theta_i: (x, y) -> (c x + s y, -s x + c y) takes v_i to +x.
      const double c = centres.vx_[c_slot] / speed;
      const double s = centres.vy_[c_slot] / speed;
      piece.centres += 1.0;
      const Eigen::Vector2d own = later.velocity[i] - later_mean;
      piece.origin_x += c * own.x() + s * own.y();
      piece.origin_y += c * own.y() - s * own.x();
      binner.centre({centres.x_[c_slot], centres.y_[c_slot]}, cells.slot_of_[i], c, s,
                    piece.scratch, piece.binned.data());
    }
  };

  FlowFieldSums sums;
  sums.sum_x.assign(n_bins, 0.0);
  sums.sum_y.assign(n_bins, 0.0);
  sums.count.assign(n_bins, 0.0);
  const auto fold = [&sums, n_bins](const Piece& piece) {
    for (std::size_t b = 0; b < n_bins; ++b) {
      sums.sum_x[b] += piece.binned[3 * b];
      sums.sum_y[b] += piece.binned[3 * b + 1];
      sums.count[b] += piece.binned[3 * b + 2];
    }
    sums.centres += piece.centres;
    sums.skipped += piece.skipped;
    sums.origin_x += piece.origin_x;
    sums.origin_y += piece.origin_y;
  };

  // Pieces: runs of centres in cell order. As many as keep clearing and adding a piece's grid
  // small beside its pairs (an estimate from the density), up to 64 for the threads to share.
  const std::size_t n = origin.size();
  const double pairs = static_cast<double>(n) * static_cast<double>(later.size()) / area * 4.0 *
                       grid.half_width() * grid.half_width();
  const auto pieces = static_cast<std::size_t>(
      std::clamp(std::floor(pairs / (100.0 * static_cast<double>(n_bins))), 1.0, 64.0));
  const std::size_t workers = std::clamp<std::size_t>(threads, 1, pieces);
  buffers.workers.resize(std::max(buffers.workers.size(), workers));
  for (std::size_t t = 0; t < workers; ++t) buffers.workers[t].binned.resize(3 * (n_bins + 8));

  // Each worker takes the next piece, sums it, then waits for its turn to add it: the pieces
  // are added in order whatever the number of workers.
  std::atomic<std::size_t> next{0};
  std::mutex mutex;
  std::condition_variable turn;
  std::size_t added = 0;
  const auto work = [&](Piece& piece) {
    for (std::size_t p = next++; p < pieces; p = next++) {
      scan(n * p / pieces, n * (p + 1) / pieces, piece);
      std::unique_lock lock(mutex);
      turn.wait(lock, [&] { return added == p; });
      fold(piece);
      ++added;
      turn.notify_all();
    }
  };
  {
    std::vector<std::jthread> helpers;
    for (std::size_t t = 1; t < workers; ++t) {
      helpers.emplace_back(work, std::ref(buffers.workers[t]));
    }
    work(buffers.workers[0]);
  }  // joins
  return sums;
}

}  // namespace gran::analysis::detail
