#include "gran/analysis/log_fit.hpp"

#include <gsl/gsl_errno.h>
#include <gsl/gsl_fit.h>

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "number_text.hpp"

namespace gran::analysis {
namespace {

/// Turns GSL's abort-on-error handler off for the lifetime of the guard; errors come back as
/// return codes instead.
class GslErrorHandlerOff {
 public:
  GslErrorHandlerOff() : previous_(gsl_set_error_handler_off()) {}
  ~GslErrorHandlerOff() { gsl_set_error_handler(previous_); }
  GslErrorHandlerOff(const GslErrorHandlerOff&) = delete;
  GslErrorHandlerOff& operator=(const GslErrorHandlerOff&) = delete;

 private:
  gsl_error_handler_t* previous_;
};

}  // namespace

double LogFit::operator()(double box) const {
  return a + b * std::log2(box / l0);
}

LogFit fit_log2(std::span<const double> box, std::span<const double> value,
                std::span<const double> error, double l0) {
  if (box.size() != value.size() || box.size() != error.size()) {
    throw std::invalid_argument("--fit: box, value and error series differ in length");
  }
  const std::size_t n = box.size();
  if (n < 2) {
    throw std::invalid_argument("--fit: a line needs at least two runs with different L, found " +
                                std::to_string(n) + " run" + (n == 1 ? "" : "s"));
  }
  if (!(l0 > 0.0 && std::isfinite(l0))) {
    throw std::invalid_argument("--l0: expected a positive box edge, found " +
                                detail::number_text(l0));
  }
  std::vector<double> x(n);
  std::vector<double> w(n);
  bool all_equal = true;
  for (std::size_t i = 0; i < n; ++i) {
    if (!(box[i] > 0.0 && std::isfinite(box[i]))) {
      throw std::invalid_argument("--fit: box edges must be positive, found " +
                                  detail::number_text(box[i]));
    }
    if (!(error[i] > 0.0 && std::isfinite(error[i])) || !std::isfinite(value[i])) {
      throw std::invalid_argument("--fit: run with L = " + detail::number_text(box[i]) +
                                  " has no usable error bar (" + detail::number_text(error[i]) +
                                  "); a weighted fit needs a positive error for every run");
    }
    x[i] = std::log2(box[i] / l0);
    w[i] = 1.0 / (error[i] * error[i]);
    if (box[i] != box[0]) all_equal = false;
  }
  if (all_equal) {
    throw std::invalid_argument("--fit: all " + std::to_string(n) +
                                " runs have the same L = " + detail::number_text(box[0]) +
                                "; a line in log2(L/L0) needs at least two different L");
  }

  LogFit fit;
  fit.l0 = l0;
  fit.points = n;
  fit.degrees_of_freedom = n - 2;
  double cov00 = 0.0;
  double cov01 = 0.0;
  double cov11 = 0.0;
  const GslErrorHandlerOff guard;
  const int status = gsl_fit_wlinear(x.data(), 1, w.data(), 1, value.data(), 1, n, &fit.a, &fit.b,
                                     &cov00, &cov01, &cov11, &fit.chi_squared);
  if (status != GSL_SUCCESS) {
    throw std::invalid_argument(std::string("--fit: GSL weighted fit failed: ") +
                                gsl_strerror(status));
  }
  fit.a_error = std::sqrt(cov00);
  fit.b_error = std::sqrt(cov11);
  fit.covariance_ab = cov01;
  fit.chi_squared_per_dof = fit.degrees_of_freedom > 0
                                ? fit.chi_squared / static_cast<double>(fit.degrees_of_freedom)
                                : std::numeric_limits<double>::quiet_NaN();
  return fit;
}

}  // namespace gran::analysis
