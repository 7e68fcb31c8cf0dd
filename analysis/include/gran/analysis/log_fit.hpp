#pragma once
// Weighted straight-line fit G = a + b log2(L / L0) of a quantity against box size (paper
// Fig. 2), with GSL's gsl_fit_wlinear.

#include <cstddef>
#include <span>

namespace gran::analysis {

struct LogFit {
  double l0 = 0.0;       ///< reference box edge L0, sigma
  double a = 0.0;        ///< intercept: G at L = L0
  double b = 0.0;        ///< slope per doubling of L
  double a_error = 0.0;  ///< standard errors from the weights (not rescaled by chi^2/dof)
  double b_error = 0.0;
  double covariance_ab = 0.0;
  double chi_squared = 0.0;
  std::size_t points = 0;
  std::size_t degrees_of_freedom = 0;  ///< points - 2
  double chi_squared_per_dof = 0.0;    ///< NaN for two points (no degrees of freedom)

  [[nodiscard]] double operator()(double box) const;  ///< a + b log2(box / l0)
};

/// Fits y(L) with standard errors `error`. Throws std::invalid_argument (naming --fit) for fewer
/// than two points, boxes that are all equal, non-positive boxes or L0, and errors that are not
/// positive and finite (a weighted fit needs them).
LogFit fit_log2(std::span<const double> box, std::span<const double> value,
                std::span<const double> error, double l0);

}  // namespace gran::analysis
