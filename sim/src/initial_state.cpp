#include "gran/sim/initial_state.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace gran::sim {

InitialState make_lattice_state(std::size_t particles, double box, double temperature, Rng& rng) {
  // Rows of a triangular lattice (an even number, so the half-spacing offset of alternate rows
  // is periodic); pick the row count that maximises the nearest-neighbour distance.
  std::size_t best_rows = 0;
  std::size_t best_columns = 0;
  double best_distance = 0.0;
  const auto max_rows =
      static_cast<std::size_t>(2.0 * std::sqrt(static_cast<double>(particles))) + 2;
  for (std::size_t rows = 2; rows <= max_rows; rows += 2) {
    const std::size_t columns = (particles + rows - 1) / rows;
    if (columns < 2) continue;
    const double ax = box / static_cast<double>(columns);
    const double ay = box / static_cast<double>(rows);
    const double d = std::min({ax, std::sqrt(0.25 * ax * ax + ay * ay), 2.0 * ay});
    if (d > best_distance) {
      best_distance = d;
      best_rows = rows;
      best_columns = columns;
    }
  }
  if (best_distance < 1.0 + 1e-9) {
    throw std::invalid_argument(
        "--packing: no lattice start fits " + std::to_string(particles) +
        " disks in a box of side " + std::to_string(box) +
        " sigma with neighbours >= sigma apart (packing too high for a lattice start)");
  }
  InitialState state;
  state.position.reserve(particles);
  const double ax = box / static_cast<double>(best_columns);
  const double ay = box / static_cast<double>(best_rows);
  for (std::size_t k = 0; k < particles; ++k) {
    const std::size_t row = k / best_columns;
    const std::size_t column = k % best_columns;
    const double x = (static_cast<double>(column) + 0.25 + 0.5 * static_cast<double>(row % 2)) * ax;
    const double y = (static_cast<double>(row) + 0.5) * ay;
    state.position.emplace_back(x, y);
  }
  state.velocity.resize(particles);
  Eigen::Vector2d sum = Eigen::Vector2d::Zero();
  for (auto& v : state.velocity) {
    v = Eigen::Vector2d{rng.normal(), rng.normal()};
    sum += v;
  }
  const Eigen::Vector2d mean = sum / static_cast<double>(particles);
  double sum2 = 0.0;
  for (auto& v : state.velocity) {
    v -= mean;
    sum2 += v.squaredNorm();
  }
  // T = (1/2N) sum |v|^2 exactly (V_cm = 0 up to rounding).
  const double scale = std::sqrt(temperature * 2.0 * static_cast<double>(particles) / sum2);
  for (auto& v : state.velocity) v *= scale;
  return state;
}

}  // namespace gran::sim
