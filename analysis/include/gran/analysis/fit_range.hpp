#pragma once
// Which runs a --fit uses (the --fit-range option). The paper fits all four boxes and,
// separately, the three largest.

#include <cstddef>
#include <span>
#include <string>
#include <vector>

namespace gran::analysis {

/// Forms accepted by parse():
///   all            every run
///   LMIN:LMAX      runs with LMIN <= L <= LMAX (sigma); either bound may be empty (`100:`)
///   largest=K      the K runs with the largest L
///   smallest=K     the K runs with the smallest L
class FitRange {
 public:
  enum class Kind { all, box_interval, largest, smallest };

  /// Throws std::invalid_argument naming --fit-range and the accepted forms.
  static FitRange parse(const std::string& text);

  /// Indices (into `box`) of the selected runs, in increasing L (ties keep input order). An
  /// interval may select nothing; the fit then reports the degenerate input. Throws
  /// std::invalid_argument if largest/smallest asks for more runs than there are.
  [[nodiscard]] std::vector<std::size_t> select(std::span<const double> box) const;

  [[nodiscard]] std::string to_string() const;
  [[nodiscard]] Kind kind() const { return kind_; }

 private:
  void check_count(std::size_t runs) const;

  Kind kind_ = Kind::all;
  double low_ = 0.0;   ///< sigma; -inf when open
  double high_ = 0.0;  ///< sigma; +inf when open
  std::size_t count_ = 0;
  std::string text_ = "all";
};

}  // namespace gran::analysis
