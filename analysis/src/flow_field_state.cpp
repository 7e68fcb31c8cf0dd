// FlowField's samples as plain arrays (compute.hpp), for partial results.

#include <array>
#include <cstddef>
#include <utility>

#include "gran/analysis/flow_field.hpp"

namespace gran::analysis {
namespace {

/// The per-bin sums of FlowFieldSums, by state array name.
constexpr std::array bin_sums{std::pair{"sum_x", &FlowFieldSums::sum_x},
                              std::pair{"sum_y", &FlowFieldSums::sum_y},
                              std::pair{"count", &FlowFieldSums::count}};
/// ... and its scalars.
constexpr std::array scalars{
    std::pair{"centres", &FlowFieldSums::centres}, std::pair{"skipped", &FlowFieldSums::skipped},
    std::pair{"origin_x", &FlowFieldSums::origin_x},
    std::pair{"origin_y", &FlowFieldSums::origin_y}, std::pair{"density", &FlowFieldSums::density}};

}  // namespace

ComputeState FlowField::state() const {
  ComputeState s;
  s.series = series_;
  const std::size_t bins = grid_.bins();
  for (const auto& [name, member] : bin_sums) {
    StateArray a{name, bins, {}};
    for (const FlowFieldSums& f : sums_) {
      a.values.insert(a.values.end(), (f.*member).begin(), (f.*member).end());
    }
    s.arrays.push_back(std::move(a));
  }
  for (const auto& [name, member] : scalars) {
    StateArray a{name, 1, {}};
    for (const FlowFieldSums& f : sums_) a.values.push_back(f.*member);
    s.arrays.push_back(std::move(a));
  }
  return s;
}

void FlowField::restore(const ComputeState& state) {
  const std::size_t bins = grid_.bins();
  std::vector<FlowFieldSums> sums(state.samples());
  for (const auto& [name, member] : bin_sums) {
    const std::vector<double>& values = state.array(name, bins).values;
    for (std::size_t f = 0; f < sums.size(); ++f) {
      const auto from = values.begin() + static_cast<std::ptrdiff_t>(f * bins);
      (sums[f].*member).assign(from, from + static_cast<std::ptrdiff_t>(bins));
    }
  }
  for (const auto& [name, member] : scalars) {
    const std::vector<double>& values = state.array(name, 1).values;
    for (std::size_t f = 0; f < sums.size(); ++f) sums[f].*member = values[f];
  }
  sums_ = std::move(sums);
  series_ = state.series;
}

}  // namespace gran::analysis
