#include "gran/analysis/structure_factor_hankel.hpp"

#include <array>
#include <cmath>
#include <stdexcept>

namespace gran::analysis {
namespace {

/// Area average of J_nu(k r) over r in [lo, hi]: int r J dr / int r dr, 4-point Gauss-Legendre.
double bin_bessel(double nu, double k, double lo, double hi) {
  constexpr std::array<double, 4> node{-0.8611363115940526, -0.3399810435848563, 0.3399810435848563,
                                       0.8611363115940526};
  constexpr std::array<double, 4> weight{0.3478548451374538, 0.6521451548625461, 0.6521451548625461,
                                         0.3478548451374538};
  const double mid = 0.5 * (lo + hi);
  const double half = 0.5 * (hi - lo);
  double num = 0.0;
  double den = 0.0;
  for (std::size_t q = 0; q < node.size(); ++q) {
    const double r = mid + half * node[q];
    num += weight[q] * r * std::cyl_bessel_j(nu, k * r);
    den += weight[q] * r;
  }
  return den > 0.0 ? num / den : std::cyl_bessel_j(nu, k * mid);
}

}  // namespace

StructureFromCorrelation structure_from_correlation(
    std::span<const double> r_lower, std::span<const double> r_upper, std::span<const double> pairs,
    std::span<const double> par, std::span<const double> perp, std::size_t particles, double self,
    std::span<const double> k) {
  const std::size_t bins = r_lower.size();
  if (r_upper.size() != bins || pairs.size() != bins || par.size() != bins || perp.size() != bins) {
    throw std::invalid_argument(
        "structure from correlation: r_lower, r_upper, pairs, par and perp differ in length");
  }
  if (particles == 0) {
    throw std::invalid_argument("structure from correlation: particles must be positive");
  }
  for (std::size_t b = 0; b < bins; ++b) {
    if (!(r_upper[b] >= r_lower[b]) || !(r_lower[b] >= 0.0)) {
      throw std::invalid_argument("structure from correlation: bin " + std::to_string(b) +
                                  " has edges out of order");
    }
  }
  StructureFromCorrelation out{std::vector<double>(k.size(), self),
                               std::vector<double>(k.size(), self)};
  const double per_particle = 2.0 / static_cast<double>(particles);
  for (std::size_t b = 0; b < bins; ++b) {
    if (!(pairs[b] > 0.0) || !std::isfinite(par[b]) || !std::isfinite(perp[b])) continue;
    const double sum = 0.5 * (par[b] + perp[b]);
    const double difference = 0.5 * (par[b] - perp[b]);
    for (std::size_t q = 0; q < k.size(); ++q) {
      const double j0 = bin_bessel(0.0, k[q], r_lower[b], r_upper[b]);
      const double j2 = bin_bessel(2.0, k[q], r_lower[b], r_upper[b]);
      out.s_par[q] += per_particle * pairs[b] * (sum * j0 - difference * j2);
      out.s_perp[q] += per_particle * pairs[b] * (sum * j0 + difference * j2);
    }
  }
  return out;
}

}  // namespace gran::analysis
