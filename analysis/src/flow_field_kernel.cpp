#include "flow_field_kernel.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <condition_variable>
#include <cstdint>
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

/// floor(a / b) for b > 0.
int floor_div(int a, int b) {
  return a / b - (a % b < 0 ? 1 : 0);
}

/// One particle as the pair loop reads it: wrapped position, sigma, and velocity, v0.
struct Slot {
  double x, y, vx, vy;
};

/// Positions and velocities of one frame sorted into a grid of cells, rows of cells one after
/// another, so that the particles of a run of cells along a row are one run of slots.
class CellList {
 public:
  /// Cells of about `width` (column width, row height), sigma.
  CellList(const FrameView& frame, const Eigen::Vector2d& velocity_offset,
           const Eigen::Vector2d& width)
      : box_(frame.box) {
    const std::size_t n = frame.size();
    // At most 2 sqrt(N) rows and 8 N cells: wider cells find the same neighbours, and a vast box
    // cannot ask for more cells than that or overflow the int count.
    const double max_rows = std::max(1.0, std::floor(2.0 * std::sqrt(static_cast<double>(n))));
    rows_ = static_cast<int>(std::clamp(std::floor(box_.y() / width.y()), 1.0, max_rows));
    const double max_columns = std::clamp(std::floor(8.0 * static_cast<double>(n) / rows_), 1.0,
                                          static_cast<double>(1 << 30) / rows_);
    columns_ = static_cast<int>(std::clamp(std::floor(box_.x() / width.x()), 1.0, max_columns));
    width_ = {box_.x() / columns_, box_.y() / rows_};
    std::vector<std::size_t> cell_of(n);
    start_.assign(static_cast<std::size_t>(columns_) * static_cast<std::size_t>(rows_) + 1, 0);
    for (std::size_t j = 0; j < n; ++j) {
      cell_of[j] = cell_index(wrap(frame.position[j]));
      ++start_[cell_of[j] + 1];
    }
    for (std::size_t c = 1; c < start_.size(); ++c) start_[c] += start_[c - 1];
    std::vector<std::size_t> fill(start_.begin(), start_.end() - 1);
    slots_.resize(n);
    index_.resize(n);
    slot_of_.resize(n);
    for (std::size_t j = 0; j < n; ++j) {
      const std::size_t slot = fill[cell_of[j]]++;
      const Eigen::Vector2d p = wrap(frame.position[j]);
      const Eigen::Vector2d v = frame.velocity[j] - velocity_offset;
      slots_[slot] = {p.x(), p.y(), v.x(), v.y()};
      index_[slot] = j;
      slot_of_[j] = slot;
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

  int columns_ = 1;
  int rows_ = 1;
  Eigen::Vector2d box_;
  Eigen::Vector2d width_;            ///< column width, row height, sigma
  std::vector<std::size_t> start_;   ///< particles of cell c are slots start_[c] .. start_[c+1)
  std::vector<Slot> slots_;          ///< position (wrapped) and velocity, in cell order
  std::vector<std::size_t> index_;   ///< original particle index of each slot
  std::vector<std::size_t> slot_of_; ///< slot of each original particle index
};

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
  std::size_t outside;  ///< first of the eight miss bins
  double margin;        ///< sigma: widens every run past the rounding of the positions

  /// The centre at `home` (wrapped), rotated by (c, s), whose own slot in `cells` is `self`.
  /// Visits, row of cells by row, the run of cells that meets the rotated grid.
  void centre(const Slot& home, std::size_t self, double c, double s, double* binned) const {
    // The rotated grid is a square with corners right (reach, q), top (-q, reach), left
    // (-reach, -q) and bottom (q, -reach) about the centre.
    const double reach = half_width * (std::abs(c) + std::abs(s));
    const double q = half_width * (s * std::copysign(1.0, c) - c * std::copysign(1.0, s));
    // The largest x of the square between heights y0 <= y1 (both within +-reach).
    const auto right_edge = [reach, q](double y0, double y1) {
      if (y1 < q) return q + (reach - q) * (y1 + reach) / (q + reach);
      if (y0 > q) return reach - (reach + q) * (y0 - q) / (reach - q);
      return reach;
    };
    const double height = cells.width_.y();
    const double width = cells.width_.x();
    const int first_row = static_cast<int>(std::floor((home.y - reach - margin) / height));
    const int last_row = static_cast<int>(std::floor((home.y + reach + margin) / height));
    for (int row = first_row; row <= last_row; ++row) {
      const double y0 = std::max(-reach, row * height - home.y - margin);
      const double y1 = std::min(reach, (row + 1) * height - home.y + margin);
      if (y0 > y1) continue;
      // The square is symmetric about the centre: its smallest x there is minus the largest
      // x between -y1 and -y0.
      const int first_column =
          static_cast<int>(std::floor((home.x - right_edge(-y1, -y0) - margin) / width));
      const int last_column =
          static_cast<int>(std::floor((home.x + right_edge(y0, y1) + margin) / width));
      const int image_y = floor_div(row, cells.rows_);
      const std::size_t row_start = static_cast<std::size_t>(row - image_y * cells.rows_) *
                                    static_cast<std::size_t>(cells.columns_);
      const double base_y = static_cast<double>(image_y) * cells.box_.y() - home.y;
      const int last_image = floor_div(last_column, cells.columns_);
      for (int image_x = floor_div(first_column, cells.columns_); image_x <= last_image;
           ++image_x) {
        const int shift = image_x * cells.columns_;
        const auto from = static_cast<std::size_t>(std::max(first_column - shift, 0));
        const auto to = static_cast<std::size_t>(std::min(last_column - shift, cells.columns_ - 1));
        run(cells.start_[row_start + from], cells.start_[row_start + to + 1],
            static_cast<double>(image_x) * cells.box_.x() - home.x, base_y, self, c, s, binned);
      }
    }
  }

  /// Slots begin..end, seen from the periodic image that puts them at (x + base_x, y + base_y).
  void run(std::size_t begin, std::size_t end, double base_x, double base_y, std::size_t self,
           double c, double s, double* binned) const {
    // Locals: the stores into `binned` could otherwise alias these members.
    const double scale = inv_bin;
    const double shift = bin_shift;
    const auto n_side = static_cast<std::uint64_t>(side);
    const std::size_t miss = outside;
    const Slot* slots = cells.slots_.data();
    for (std::size_t slot = begin; slot < end; ++slot) {
      const Slot& p = slots[slot];
      const double dx = p.x + base_x;
      const double dy = p.y + base_y;
      const double fx = (c * dx + s * dy) * scale + shift;
      const double fy = (c * dy - s * dx) * scale + shift;
      // 0 <= f < side, exactly, without a branch: the sign bit, then the truncated value (fx,
      // fy are bounded by the box size, so the conversions are defined).
      const auto ix = static_cast<std::uint64_t>(static_cast<std::int64_t>(fx));
      const auto iy = static_cast<std::uint64_t>(static_cast<std::int64_t>(fy));
      const std::uint64_t inside = static_cast<std::uint64_t>(!std::signbit(fx)) &
                                   static_cast<std::uint64_t>(!std::signbit(fy)) &
                                   static_cast<std::uint64_t>(ix < n_side) &
                                   static_cast<std::uint64_t>(iy < n_side) &
                                   static_cast<std::uint64_t>(slot != self);
      const std::uint64_t hit = iy * n_side + ix;
      const std::uint64_t missed = miss + (slot & 7);
      const std::uint64_t bin = missed ^ ((hit ^ missed) & (0 - inside));
      double* target = binned + 3 * bin;
      target[0] += c * p.vx + s * p.vy;
      target[1] += c * p.vy - s * p.vx;
      target[2] += 1.0;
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
};

}  // namespace

FlowFieldSums flow_field_sums(const FrameView& origin, const FrameView& later,
                              const FlowGrid& grid, bool subtract_mean_velocity,
                              std::size_t threads) {
  const Eigen::Vector2d origin_mean =
      subtract_mean_velocity ? mean_velocity(origin) : Eigen::Vector2d::Zero();
  const Eigen::Vector2d later_mean =
      subtract_mean_velocity ? mean_velocity(later) : Eigen::Vector2d::Zero();
  // Rows of about one mean spacing: fewer rows cost fewer runs per centre, lower ones fewer
  // pairs outside the grid. Narrow columns: a run's ends cut close to the grid at no cost.
  const double area = later.box.x() * later.box.y();
  const double spacing = std::sqrt(area / std::max(1.0, static_cast<double>(later.size())));
  const Eigen::Vector2d cell_width{0.25 * spacing, 1.2 * spacing};
  const CellList cells(later, later_mean, cell_width);
  // Centres in the same cell order, so consecutive centres read the same rows of cells.
  const CellList centres(origin, origin_mean, cell_width);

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
                      n_bins,
                      1e-9 * (later.box.x() + later.box.y())};
  const auto scan = [&](std::size_t first_slot, std::size_t last_slot, Piece& piece) {
    std::fill(piece.binned.begin(), piece.binned.end(), 0.0);
    piece.centres = piece.skipped = piece.origin_x = piece.origin_y = 0.0;
    for (std::size_t c_slot = first_slot; c_slot < last_slot; ++c_slot) {
      const Slot& centre = centres.slots_[c_slot];
      const std::size_t i = centres.index_[c_slot];
      const double speed = std::hypot(centre.vx, centre.vy);
      if (!(speed > min_speed)) {
        piece.skipped += 1.0;
        continue;
      }
      // Clockwise rotation by theta_i: (x, y) -> (c x + s y, -s x + c y) takes v_i to +x.
      const double c = centre.vx / speed;
      const double s = centre.vy / speed;
      piece.centres += 1.0;
      const Eigen::Vector2d own = later.velocity[i] - later_mean;
      piece.origin_x += c * own.x() + s * own.y();
      piece.origin_y += c * own.y() - s * own.x();
      binner.centre(centre, cells.slot_of_[i], c, s, piece.binned.data());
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
  const double pairs = static_cast<double>(n) * static_cast<double>(later.size()) / area *
                       4.0 * grid.half_width() * grid.half_width();
  const auto pieces = static_cast<std::size_t>(
      std::clamp(std::floor(pairs / (100.0 * static_cast<double>(n_bins))), 1.0, 64.0));
  const std::size_t workers = std::clamp<std::size_t>(threads, 1, pieces);
  std::vector<Piece> buffers(workers);
  for (Piece& piece : buffers) piece.binned.resize(3 * (n_bins + 8));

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
    for (std::size_t t = 1; t < workers; ++t) helpers.emplace_back(work, std::ref(buffers[t]));
    work(buffers[0]);
  }  // joins
  return sums;
}

}  // namespace gran::analysis::detail
