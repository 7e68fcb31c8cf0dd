#include "gran/analysis/compute.hpp"

#include <numeric>
#include <stdexcept>
#include <variant>

namespace gran::analysis {

std::size_t ComputeState::samples() const {
  return std::accumulate(series.begin(), series.end(), std::size_t{0});
}

const StateArray& ComputeState::array(const std::string& name, std::size_t width) const {
  for (const StateArray& a : arrays) {
    if (a.name != name) continue;
    if (a.width != width || a.values.size() != samples() * width) {
      throw std::invalid_argument(
          "state array " + name + ": expected " + std::to_string(samples()) + " samples of " +
          std::to_string(width) + " values, found " + std::to_string(a.values.size()) +
          " values of width " + std::to_string(a.width));
    }
    return a;
  }
  throw std::invalid_argument("state array " + name + ": expected it, found none");
}

std::string ComputeState::text(const std::string& key) const {
  const auto it = attributes.find(key);
  if (it != attributes.end()) {
    if (const auto* value = std::get_if<std::string>(&it->second)) return *value;
  }
  throw std::invalid_argument("state attribute " + key + ": expected a text, found none");
}

double ComputeState::number(const std::string& key) const {
  const auto it = attributes.find(key);
  if (it != attributes.end()) {
    if (const auto* value = std::get_if<double>(&it->second)) return *value;
    if (const auto* value = std::get_if<std::int64_t>(&it->second)) {
      return static_cast<double>(*value);
    }
  }
  throw std::invalid_argument("state attribute " + key + ": expected a number, found none");
}

void join_series(std::vector<std::size_t>& series, std::span<const std::size_t> more, Series how) {
  if (more.empty()) return;
  std::size_t first = 0;
  if (how == Series::continued && !series.empty()) series.back() += more[first++];
  series.insert(series.end(), more.begin() + static_cast<std::ptrdiff_t>(first), more.end());
}

}  // namespace gran::analysis
