#include "gran/analysis/fit_range.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <limits>
#include <numeric>
#include <stdexcept>
#include <string_view>

namespace gran::analysis {
namespace {

[[noreturn]] void bad_range(const std::string& text, const std::string& why) {
  throw std::invalid_argument("--fit-range: cannot use '" + text + "': " + why +
                              "; expected all, LMIN:LMAX (sigma, either side may be empty), "
                              "largest=K or smallest=K");
}

double parse_bound(const std::string& text, std::string_view field, double open) {
  if (field.empty()) return open;
  double value = 0.0;
  const auto [end, ec] = std::from_chars(field.data(), field.data() + field.size(), value);
  if (ec != std::errc{} || end != field.data() + field.size() || !std::isfinite(value)) {
    bad_range(text, "'" + std::string(field) + "' is not a number");
  }
  return value;
}

std::size_t parse_count(const std::string& text, std::string_view field) {
  std::size_t value = 0;
  const auto [end, ec] = std::from_chars(field.data(), field.data() + field.size(), value);
  if (ec != std::errc{} || end != field.data() + field.size() || value < 1) {
    bad_range(text, "K must be a positive integer");
  }
  return value;
}

}  // namespace

FitRange FitRange::parse(const std::string& text) {
  FitRange range;
  range.text_ = text;
  const std::string_view view(text);
  if (view == "all") return range;
  for (const auto& [prefix, kind] : {std::pair{std::string_view("largest="), Kind::largest},
                                     std::pair{std::string_view("smallest="), Kind::smallest}}) {
    if (view.starts_with(prefix)) {
      range.kind_ = kind;
      range.count_ = parse_count(text, view.substr(prefix.size()));
      return range;
    }
  }
  const auto colon = view.find(':');
  if (colon == std::string_view::npos || view.find(':', colon + 1) != std::string_view::npos) {
    bad_range(text, "unknown form");
  }
  range.kind_ = Kind::box_interval;
  range.low_ = parse_bound(text, view.substr(0, colon), -std::numeric_limits<double>::infinity());
  range.high_ = parse_bound(text, view.substr(colon + 1), std::numeric_limits<double>::infinity());
  if (range.low_ > range.high_) bad_range(text, "LMIN is larger than LMAX");
  return range;
}

std::vector<std::size_t> FitRange::select(std::span<const double> box) const {
  std::vector<std::size_t> order(box.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::stable_sort(order.begin(), order.end(),
                   [&box](std::size_t i, std::size_t j) { return box[i] < box[j]; });
  switch (kind_) {
    case Kind::all:
      return order;
    case Kind::box_interval: {
      std::vector<std::size_t> kept;
      for (std::size_t i : order) {
        if (box[i] >= low_ && box[i] <= high_) kept.push_back(i);
      }
      return kept;
    }
    case Kind::largest: {
      check_count(order.size());
      const std::size_t keep = count_;
      return {order.end() - static_cast<std::ptrdiff_t>(keep), order.end()};
    }
    case Kind::smallest: {
      check_count(order.size());
      const std::size_t keep = count_;
      return {order.begin(), order.begin() + static_cast<std::ptrdiff_t>(keep)};
    }
  }
  return order;
}

std::string FitRange::to_string() const {
  return text_;
}

void FitRange::check_count(std::size_t runs) const {
  if (count_ > runs) {
    throw std::invalid_argument("--fit-range " + text_ + ": asks for " + std::to_string(count_) +
                                " runs, only " + std::to_string(runs) + " given");
  }
}

}  // namespace gran::analysis
