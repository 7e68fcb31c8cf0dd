#include "gran/sim/cell_grid.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>

#include "gran/sim/error.hpp"
#include "gran/sim/motion.hpp"

namespace gran::sim {

CellGrid::CellGrid(double box, std::size_t particles, double sigma) : box_(box) {
  const int by_size = static_cast<int>(std::floor(box / sigma));
  const int by_count =
      static_cast<int>(std::floor(2.0 * std::sqrt(static_cast<double>(particles))));
  // At most CellPlace::max_cells_per_side (32767) per side: wider cells are still correct.
  m_ = std::max(3, std::min({by_size, by_count, CellPlace::max_cells_per_side}));
  if (by_size < 3) {
    throw SimulationError("box side " + std::to_string(box) +
                          " sigma: expected at least 3 cells of side >= sigma");
  }
  w_ = box / m_;
  inverse_w_ = m_ / box;
  // Centres at mutual distance >= sigma in a w x w square: at most 4 while w < sqrt(2) sigma;
  // otherwise bound by area (disks of area pi/4 sigma^2 in (w + sigma)^2 at close packing).
  if (w_ < std::numbers::sqrt2 * sigma * 0.999) {
    capacity_ = 4;
  } else {
    const double area = (w_ + sigma) * (w_ + sigma);
    capacity_ =
        static_cast<int>(std::ceil(area / (0.25 * std::numbers::pi * sigma * sigma) * 0.9069)) + 1;
  }
  if (capacity_ > 255) throw SimulationError("cells too large for the slot table");
  walls_.resize(static_cast<std::size_t>(m_) + 1);
  for (int c = 0; c <= m_; ++c) walls_[static_cast<std::size_t>(c)] = c * w_;
  walls_[static_cast<std::size_t>(m_)] = box;
  neighbour_.resize(3 * static_cast<std::size_t>(m_));
  shift_.resize(3 * static_cast<std::size_t>(m_));
  for (int c = 0; c < m_; ++c) {
    for (int k = 0; k < 3; ++k) {
      int n = c + k - 1;
      double s = 0.0;
      if (n < 0) {
        n += m_;
        s = -box;
      } else if (n >= m_) {
        n -= m_;
        s = box;
      }
      neighbour_[static_cast<std::size_t>(3 * c + k)] = n;
      shift_[static_cast<std::size_t>(3 * c + k)] = s;
    }
  }
  const auto cells = static_cast<std::size_t>(m_) * static_cast<std::size_t>(m_);
  slots_.assign(cells * static_cast<std::size_t>(capacity_), -1);
  count_.assign(cells, 0);
}

int CellGrid::column_of(double x) const {
  const int c = static_cast<int>(x * inverse_w_);
  if (c < 0) return 0;
  if (c >= m_) return m_ - 1;
  // Make the column agree with the wall table exactly (x * (M / L) can round across a wall).
  if (x < walls_[static_cast<std::size_t>(c)]) return c - 1 >= 0 ? c - 1 : 0;
  if (x >= walls_[static_cast<std::size_t>(c) + 1]) return c + 1 < m_ ? c + 1 : m_ - 1;
  return c;
}

void CellGrid::clear() {
  std::fill(count_.begin(), count_.end(), std::uint8_t{0});
}

void CellGrid::insert(int cell, std::int32_t particle) {
  auto& n = count_[static_cast<std::size_t>(cell)];
  if (n >= capacity_) {
    throw SimulationError("cell " + std::to_string(cell) + " holds more than " +
                          std::to_string(capacity_) + " disks when adding particle " +
                          std::to_string(particle) + ": the disks overlap");
  }
  slots_[static_cast<std::size_t>(cell * capacity_ + n)] = particle;
  ++n;
}

void CellGrid::remove(int cell, std::int32_t particle) {
  auto& n = count_[static_cast<std::size_t>(cell)];
  std::int32_t* s = &slots_[static_cast<std::size_t>(cell * capacity_)];
  for (int k = 0; k < n; ++k) {
    if (s[k] == particle) {
      s[k] = s[n - 1];
      --n;
      return;
    }
  }
}

std::size_t CellGrid::memory_bytes() const {
  return slots_.capacity() * sizeof(std::int32_t) + count_.capacity() + walls_.capacity() * 8 +
         neighbour_.capacity() * sizeof(int) + shift_.capacity() * 8;
}

}  // namespace gran::sim
