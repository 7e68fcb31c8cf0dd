#include "gran/analysis/viscosity_fit.hpp"

#include <cmath>
#include <limits>
#include <tuple>
#include <utility>

#include "number_text.hpp"

namespace gran::analysis {
namespace {

constexpr double nan = std::numeric_limits<double>::quiet_NaN();

constexpr std::pair<FitStop, std::string_view> stop_names[] = {{FitStop::below_e2, "below_e2"},
                                                               {FitStop::noise, "noise"},
                                                               {FitStop::max_lag, "max_lag"},
                                                               {FitStop::fit_until, "fit_until"},
                                                               {FitStop::too_short, "too_short"}};

/// Lags 1 .. end of the window and why it ends there.
std::pair<std::size_t, FitStop> window(std::span<const double> time, std::span<const double> y,
                                       std::span<const double> error,
                                       std::optional<double> fit_until) {
  const std::size_t lags = y.size();
  if (fit_until) {
    std::size_t end = 0;
    while (end + 1 < lags && time[end + 1] <= *fit_until * (1.0 + 1e-9)) ++end;
    return {end, end == 0 ? FitStop::too_short : FitStop::fit_until};
  }
  for (std::size_t l = 1; l < lags; ++l) {
    const bool below = !(y[l] >= std::exp(-2.0));
    const bool noise = std::isfinite(error[l]) && !(y[l] >= 2.0 * error[l]);
    if (below || noise) {
      const std::size_t end = l - 1;
      if (end == 0) return {0, FitStop::too_short};
      return {end, below ? FitStop::below_e2 : FitStop::noise};
    }
  }
  return {lags - 1, lags > 1 ? FitStop::max_lag : FitStop::too_short};
}

/// Weights 1 / e^2 for lags 1 .. end, or all 1 if any error is unusable.
std::vector<double> weights(std::span<const double> error, std::size_t end) {
  std::vector<double> w(end + 1, 1.0);
  for (std::size_t l = 1; l <= end; ++l) {
    if (!(error[l] > 0.0) || !std::isfinite(error[l])) return std::vector<double>(end + 1, 1.0);
    w[l] = 1.0 / (error[l] * error[l]);
  }
  return w;
}

double chi2(std::span<const double> time, std::span<const double> y, const std::vector<double>& w,
            std::size_t end, double rate) {
  double sum = 0.0;
  for (std::size_t l = 1; l <= end; ++l) {
    const double r = y[l] - std::exp(-rate * time[l]);
    sum += w[l] * r * r;
  }
  return sum;
}

/// The rate minimising chi2 over lags 1 .. end (NaN if no finite start exists).
double fit_rate(std::span<const double> time, std::span<const double> y,
                const std::vector<double>& w, std::size_t end) {
  // Start: log-linear fit through the origin on the positive values.
  double num = 0.0;
  double den = 0.0;
  for (std::size_t l = 1; l <= end; ++l) {
    if (y[l] > 0.0 && std::isfinite(y[l])) {
      num -= w[l] * time[l] * std::log(y[l]);
      den += w[l] * time[l] * time[l];
    }
  }
  double rate = den > 0.0 ? std::max(num / den, 0.0) : nan;
  if (!std::isfinite(rate)) return nan;
  double current = chi2(time, y, w, end, rate);
  for (int iteration = 0; iteration < 100; ++iteration) {
    double gradient = 0.0;  // sum w r J, J = d model / d rate = -t exp(-rate t)
    double curvature = 0.0;
    for (std::size_t l = 1; l <= end; ++l) {
      const double model = std::exp(-rate * time[l]);
      const double jacobian = -time[l] * model;
      gradient += w[l] * (y[l] - model) * jacobian;
      curvature += w[l] * jacobian * jacobian;
    }
    if (!(curvature > 0.0)) break;
    double step = gradient / curvature;
    double next = rate + step;
    double trial = chi2(time, y, w, end, next);
    while (!(trial <= current) && std::abs(step) > 1e-15 * std::max(rate, 1e-300)) {
      step /= 2.0;
      next = rate + step;
      trial = chi2(time, y, w, end, next);
    }
    if (!(trial <= current)) break;
    const bool converged = std::abs(next - rate) <= 1e-12 * std::abs(next);
    rate = next;
    current = trial;
    if (converged) break;
  }
  return rate;
}

}  // namespace

std::string to_string(FitStop stop) {
  return detail::name_of<FitStop>(stop_names, stop);
}

ViscosityFit fit_exponential_decay(std::span<const double> time, std::span<const double> y,
                                   std::span<const double> error,
                                   const std::vector<std::vector<double>>& block_y,
                                   std::optional<double> fit_until) {
  ViscosityFit fit;
  std::tie(fit.lags, fit.stop) = window(time, y, error, fit_until);
  if (fit.lags == 0) {
    fit.rate = fit.rate_error = fit.chi2_dof = fit.until = nan;
    return fit;
  }
  fit.until = time[fit.lags];
  const std::vector<double> w = weights(error, fit.lags);
  fit.rate = fit_rate(time, y, w, fit.lags);
  fit.chi2_dof =
      fit.lags > 1 ? chi2(time, y, w, fit.lags, fit.rate) / static_cast<double>(fit.lags - 1) : nan;
  fit.rate_error = nan;
  if (block_y.size() >= 2) {
    double sum = 0.0;
    double sum_sq = 0.0;
    for (const std::vector<double>& one : block_y) {
      const double rate = fit_rate(time, one, w, fit.lags);
      sum += rate;
      sum_sq += rate * rate;
    }
    const auto m = static_cast<double>(block_y.size());
    const double mean = sum / m;
    fit.rate_error = std::sqrt(std::max(sum_sq / m - mean * mean, 0.0) * m / (m - 1.0) / m);
  }
  return fit;
}

}  // namespace gran::analysis
