// Exact pair sums for the velocity correlation functions: cell lists of side >= r_max, each
// unordered pair of cells visited once, minimum image per axis.

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <vector>

#include "gran/analysis/velocity_correlation.hpp"

namespace gran::analysis {
namespace {

double wrap(double x, double length) {
  const double w = x - length * std::floor(x / length);
  return w >= length ? 0.0 : w;  // x just below 0 can round up to length
}

double minimum_image(double d, double length) {
  if (d > 0.5 * length) return d - length;
  if (d < -0.5 * length) return d + length;
  return d;
}

/// The distinct cell offsets -1, 0, +1 along an axis of `cells` cells (fewer when the axis has
/// fewer than three cells, so that no neighbour cell is visited twice).
std::vector<int> axis_offsets(int cells) {
  if (cells == 1) return {0};
  if (cells == 2) return {0, 1};
  return {-1, 0, 1};
}

struct CellList {
  int nx = 1;
  int ny = 1;
  std::vector<std::uint32_t> start;  // nx * ny + 1 offsets into the sorted arrays
  std::vector<Eigen::Vector2d> position;
  std::vector<Eigen::Vector2d> velocity;
};

CellList build_cells(const FrameView& frame, std::span<const Eigen::Vector2d> velocity,
                     double r_max) {
  CellList cells;
  const double lx = frame.box.x();
  const double ly = frame.box.y();
  const std::size_t n = frame.size();
  // Cells at least r_max wide, and at most 2 sqrt(N) a side: wider cells find the same pairs,
  // and a vast box (a foreign file's, or numpy arrays) cannot ask for more cells than 4 N or
  // overflow the int count.
  const double max_cells = std::max(1.0, std::floor(2.0 * std::sqrt(static_cast<double>(n))));
  cells.nx = static_cast<int>(std::clamp(std::floor(lx / r_max), 1.0, max_cells));
  cells.ny = static_cast<int>(std::clamp(std::floor(ly / r_max), 1.0, max_cells));
  const std::size_t ncells =
      static_cast<std::size_t>(cells.nx) * static_cast<std::size_t>(cells.ny);
  std::vector<std::uint32_t> cell_of(n);
  cells.start.assign(ncells + 1, 0);
  std::vector<Eigen::Vector2d> wrapped(n);
  for (std::size_t i = 0; i < n; ++i) {
    wrapped[i] = {wrap(frame.position[i].x(), lx), wrap(frame.position[i].y(), ly)};
    const int cx = std::min(cells.nx - 1, static_cast<int>(wrapped[i].x() / lx * cells.nx));
    const int cy = std::min(cells.ny - 1, static_cast<int>(wrapped[i].y() / ly * cells.ny));
    cell_of[i] = static_cast<std::uint32_t>(cx * cells.ny + cy);
    ++cells.start[cell_of[i] + 1];
  }
  for (std::size_t c = 0; c < ncells; ++c) cells.start[c + 1] += cells.start[c];
  std::vector<std::uint32_t> fill(cells.start.begin(), cells.start.end() - 1);
  cells.position.resize(n);
  cells.velocity.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    const std::uint32_t slot = fill[cell_of[i]]++;
    cells.position[slot] = wrapped[i];
    cells.velocity[slot] = velocity[i];
  }
  return cells;
}

class PairBinner {
 public:
  PairBinner(CorrelationSums& sums, const Eigen::Vector2d& box, double dr, double r_max)
      : sums_(sums), lx_(box.x()), ly_(box.y()), inv_dr_(1.0 / dr), r_max2_(r_max * r_max) {}

  void add(const Eigen::Vector2d& x1, const Eigen::Vector2d& v1, const Eigen::Vector2d& x2,
           const Eigen::Vector2d& v2) {
    const double dx = minimum_image(x2.x() - x1.x(), lx_);
    const double dy = minimum_image(x2.y() - x1.y(), ly_);
    const double r2 = dx * dx + dy * dy;
    if (r2 >= r_max2_) return;
    const double r = std::sqrt(r2);
    const auto bin = std::min(sums_.bins() - 1, static_cast<std::size_t>(r * inv_dr_));
    sums_.pairs[bin] += 1.0;
    if (r2 == 0.0) {  // coincident particles: no direction; the isotropic share of v1 . v2
      const double half = 0.5 * v1.dot(v2);
      sums_.par[bin] += half;
      sums_.perp[bin] += half;
      return;
    }
    const double par1 = v1.x() * dx + v1.y() * dy;
    const double par2 = v2.x() * dx + v2.y() * dy;
    const double perp1 = v1.y() * dx - v1.x() * dy;
    const double perp2 = v2.y() * dx - v2.x() * dy;
    sums_.par[bin] += par1 * par2 / r2;
    sums_.perp[bin] += perp1 * perp2 / r2;
  }

 private:
  CorrelationSums& sums_;
  double lx_, ly_, inv_dr_, r_max2_;
};

}  // namespace

CorrelationSums correlation_sums_exact(const FrameView& frame,
                                       std::span<const Eigen::Vector2d> velocity, double dr,
                                       double r_max) {
  if (velocity.size() != frame.size()) {
    throw std::invalid_argument("correlation: velocity count differs from particle count");
  }
  if (!(dr > 0.0) || !(r_max > 0.0)) {
    throw std::invalid_argument("correlation: dr and r_max must be positive");
  }
  const auto bins = static_cast<std::size_t>(std::ceil(r_max / dr - 1e-9));
  CorrelationSums sums(bins);
  const CellList cells = build_cells(frame, velocity, r_max);
  PairBinner binner(sums, frame.box, dr, r_max);
  const std::vector<int> ox = axis_offsets(cells.nx);
  const std::vector<int> oy = axis_offsets(cells.ny);
  for (int ax = 0; ax < cells.nx; ++ax) {
    for (int ay = 0; ay < cells.ny; ++ay) {
      const int a = ax * cells.ny + ay;
      const std::uint32_t a_begin = cells.start[static_cast<std::size_t>(a)];
      const std::uint32_t a_end = cells.start[static_cast<std::size_t>(a) + 1];
      for (int dx : ox) {
        for (int dy : oy) {
          const int bx = (ax + dx + cells.nx) % cells.nx;
          const int by = (ay + dy + cells.ny) % cells.ny;
          const int b = bx * cells.ny + by;
          if (b < a) continue;  // the pair of cells {a, b} is visited from its lower index
          const std::uint32_t b_end = cells.start[static_cast<std::size_t>(b) + 1];
          for (std::uint32_t i = a_begin; i < a_end; ++i) {
            const std::uint32_t j_begin =
                (b == a) ? i + 1 : cells.start[static_cast<std::size_t>(b)];
            for (std::uint32_t j = j_begin; j < b_end; ++j) {
              binner.add(cells.position[i], cells.velocity[i], cells.position[j],
                         cells.velocity[j]);
            }
          }
        }
      }
    }
  }
  return sums;
}

}  // namespace gran::analysis
