#pragma once
// The fit of a normalised transverse current correlation y(t) = C_perp(k, t) / C_perp(k, 0)
// to exp(-Gamma t), Gamma = nu k^2 (current_correlation.hpp).
//
// Window: lags 1 .. l_end (lag 0 is 1 by construction). Automatic: up to the last lag before
// y first falls below e^-2 (`below_e2`) or below twice its own error (`noise`, where the
// signal is lost), or to the largest lag (`max_lag`); with fit_until, every lag with
// t <= fit_until (`fit_until`). A window of no lag is `too_short` (Gamma NaN).
//
// Gamma minimises chi^2 = sum_l ((y_l - exp(-Gamma t_l)) / e_l)^2, e_l the block error of y_l
// (unweighted, e_l = 1, when an error is not finite or not positive), by Gauss-Newton steps
// from the log-linear estimate, halved while chi^2 grows. The lags share their time origins,
// so their errors are correlated and chi^2 / dof is a goodness-of-fit indicator, not a test;
// the error of Gamma is instead the spread of the same fit repeated on each block's own y
// (standard error over blocks; NaN below two blocks).

#include <cstddef>
#include <optional>
#include <span>
#include <string>
#include <vector>

namespace gran::analysis {

enum class FitStop { below_e2, noise, max_lag, fit_until, too_short };

/// "below_e2", "noise", "max_lag", "fit_until", "too_short".
std::string to_string(FitStop stop);

struct ViscosityFit {
  double rate = 0.0;        ///< Gamma, 1 / (sigma/v0)
  double rate_error = 0.0;  ///< standard error over blocks (NaN below two)
  double chi2_dof = 0.0;    ///< chi^2 / (lags - 1) (NaN for one lag)
  std::size_t lags = 0;     ///< lags fitted, 1 .. lags
  double until = 0.0;       ///< time of the last lag fitted, sigma/v0
  FitStop stop = FitStop::too_short;
};

/// The fit on lags with times `time` (time[0] = 0), values `y` and errors `error`; the same
/// fit on every row of `block_y` (each a block's y over the same lags) gives the error.
ViscosityFit fit_exponential_decay(std::span<const double> time, std::span<const double> y,
                                   std::span<const double> error,
                                   const std::vector<std::vector<double>>& block_y,
                                   std::optional<double> fit_until);

}  // namespace gran::analysis
