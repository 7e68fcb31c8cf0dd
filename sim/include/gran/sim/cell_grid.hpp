#pragma once
// The cell grid of the periodic square box: M x M cells of side w = L / M >= sigma, so a disk
// can only touch disks in its own or the 8 surrounding cells. Periodic images come from
// precomputed per-column tables (neighbour column and the shift, 0 or +-L, to add to its
// coordinates): no remainder() in the hot loop. Members are kept in fixed-capacity slots per
// cell (capacity from the densest packing of centres in a w x w square).

#include <array>
#include <cstdint>
#include <vector>

namespace gran::sim {

class CellGrid {
 public:
  CellGrid() = default;
  /// Box side `box` (sigma), `particles` N: M = min(floor(L / sigma), floor(2 sqrt(N))), M >= 3.
  /// Throws SimulationError if the box is too small for three cells of side sigma.
  CellGrid(double box, std::size_t particles, double sigma);

  [[nodiscard]] int cells_per_side() const { return m_; }
  [[nodiscard]] double width() const { return w_; }
  [[nodiscard]] double box() const { return box_; }
  /// Wall positions of column/row c: [lower(c), lower(c + 1)), lower(M) = L exactly.
  [[nodiscard]] double lower(int c) const { return walls_[static_cast<std::size_t>(c)]; }
  /// Column/row of coordinate x in [0, L) (clamped to the grid).
  [[nodiscard]] int column_of(double x) const;

  /// Neighbour column k in {0, 1, 2} (offset -1, 0, +1) of column c, and the shift to add to
  /// coordinates of particles in it so they are nearest images as seen from column c.
  [[nodiscard]] int neighbour(int c, int k) const {
    return neighbour_[static_cast<std::size_t>(3 * c + k)];
  }
  [[nodiscard]] double shift(int c, int k) const {
    return shift_[static_cast<std::size_t>(3 * c + k)];
  }

  [[nodiscard]] int capacity() const { return capacity_; }
  [[nodiscard]] int count(int cell) const { return count_[static_cast<std::size_t>(cell)]; }
  /// Where count(cell) is stored (for prefetching).
  [[nodiscard]] const std::uint8_t* count_address(int cell) const {
    return &count_[static_cast<std::size_t>(cell)];
  }
  [[nodiscard]] const std::int32_t* members(int cell) const {
    return &slots_[static_cast<std::size_t>(cell * capacity_)];
  }
  void clear();
  /// Throws SimulationError if the cell is full (only possible with overlapping disks).
  void insert(int cell, std::int32_t particle);
  void remove(int cell, std::int32_t particle);
  [[nodiscard]] std::size_t memory_bytes() const;

 private:
  double box_ = 0.0, w_ = 1.0, inverse_w_ = 1.0;
  int m_ = 0;
  int capacity_ = 4;
  std::vector<double> walls_;
  std::vector<int> neighbour_;
  std::vector<double> shift_;
  std::vector<std::int32_t> slots_;
  std::vector<std::uint8_t> count_;
};

}  // namespace gran::sim
