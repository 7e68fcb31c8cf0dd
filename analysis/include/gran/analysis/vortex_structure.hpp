#pragma once
// Fields derived from a co-moving flow field (flow_field.hpp): vorticity, stream function and
// the centres of the two counter-rotating vortices, one on each side of the particle (paper
// Fig. 5).
//
// vorticity w = d u_y / dx - d u_x / dy by central differences (one-sided at the grid edge).
// The stream function psi (u_x = d psi / dy, u_y = -d psi / dx) solves the five-point Poisson
// equation lap psi = -w with psi = 0 one bin outside the grid, by a sine transform (FFTW
// RODFT00). The flow decays away from the particle, so the boundary condition matters little
// for a grid a few correlation lengths wide. A vortex centre is where the flow turns around
// and vanishes: the extremum of psi (largest |psi|) in the half y > 0 ("upper") and in the half
// y < 0 ("lower"), refined to sub-bin precision by a parabola through the neighbouring bins.
// Non-finite input values (bins never visited) count as zero flow.

#include <span>
#include <vector>

#include "gran/analysis/flow_field.hpp"

namespace gran::analysis {

struct VortexCentre {
  bool found = false;  ///< false if the half-grid has no bins or psi vanishes there
  double x = 0.0;      ///< sigma, co-moving frame (the particle at the origin moving along +x)
  double y = 0.0;      ///< sigma
  double stream_function = 0.0;  ///< psi at the extremum, v0 sigma (> 0: counter-clockwise)
  double vorticity = 0.0;        ///< w in the bin of the extremum, v0 / sigma
};

struct VortexStructure {
  std::vector<double> vorticity;        ///< per bin (FlowGrid order), v0 / sigma
  std::vector<double> stream_function;  ///< per bin, v0 sigma
  VortexCentre upper;                   ///< y > 0
  VortexCentre lower;                   ///< y < 0
};

/// Derived fields of the per-bin field (u_x, u_y) on `grid`. Throws std::invalid_argument if
/// the spans do not have grid.bins() entries.
VortexStructure vortex_structure(const FlowGrid& grid, std::span<const double> u_x,
                                 std::span<const double> u_y);

}  // namespace gran::analysis
