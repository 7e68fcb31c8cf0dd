#pragma once
// The velocity structure factors from the real-space velocity correlations (corr's table),
// for a statistically isotropic system. With the pair tensor
//   C_ij(r) = C_perp(r) delta_ij + (C_par(r) - C_perp(r)) r_i r_j / r^2
// and the angular average over the directions of k,
//   S_par(k)  = T + (2/N) sum_bins pairs(r) [ (C_par + C_perp)/2 J0(k r) - (C_par - C_perp)/2 J2(k
//   r) ], S_perp(k) = T + (2/N) sum_bins pairs(r) [ (C_par + C_perp)/2 J0(k r) + (C_par - C_perp)/2
//   J2(k r) ],
// where pairs(r) counts unordered pairs per frame in the bin (so 2 pairs / N is the pair
// density n g(r) 2 pi r dr) and T = (1/N) sum_j (v_j . k^)^2, the self term. The derivation is
// in data-schema/results/structure.md. Each Bessel function is averaged over its bin's area
// (4-point Gauss-Legendre in r with weight r), so bins of any width are placed fairly.

#include <cstddef>
#include <span>
#include <vector>

namespace gran::analysis {

struct StructureFromCorrelation {
  std::vector<double> s_par;   ///< per k, v0^2
  std::vector<double> s_perp;  ///< per k, v0^2
};

/// The relations above at each k (1/sigma). r_lower, r_upper (sigma), pairs, par, perp (v0^2):
/// corr's columns, one entry per bin; bins with no pairs or a non-finite value are skipped.
/// `self` is the self term T (m v0^2). Throws std::invalid_argument for columns of different
/// lengths, particles == 0, or a bin with r_upper < r_lower.
StructureFromCorrelation structure_from_correlation(
    std::span<const double> r_lower, std::span<const double> r_upper, std::span<const double> pairs,
    std::span<const double> par, std::span<const double> perp, std::size_t particles, double self,
    std::span<const double> k);

}  // namespace gran::analysis
