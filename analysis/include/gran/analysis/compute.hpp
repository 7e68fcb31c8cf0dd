#pragma once
// The common shape of gran's calculations, in the manner of freud's compute objects: a compute
// object is built from its configuration (which it validates), takes plain data one sample at
// a time (a formats::Frame, a pair of frames, a block of logged collisions), keeps the
// per-sample sums it needs, and reduces them on demand to values with block-average error
// bars. It never touches a file, so the CLI (trajectory_pass.hpp) and a binding that feeds
// numpy arrays get the same numbers from the same code.
//
//   accumulate(sample)  adds one sample
//   samples()           samples kept so far
//   series()            samples per series: one series, or one per seed after append()
//   append(other)       adds another object's samples as a further series; blocks never
//                       straddle two series (blocks_within in block_average.hpp), so the
//                       errors of an ensemble of seeds combine the scatter within each seed
//                       with the scatter between seeds
//   result(blocks)      the averages and their errors from `blocks` blocks per series (where
//                       a sample is itself a block, as for the collision log, result())
//   reset()             forgets every sample

#include <concepts>
#include <cstddef>
#include <vector>

namespace gran::analysis {

template <class C>
concept ComputeObject = requires(C& c, const C& other) {
  c.reset();
  c.append(other);
  { other.samples() } -> std::convertible_to<std::size_t>;
  { other.series() } -> std::convertible_to<std::vector<std::size_t>>;
};

}  // namespace gran::analysis
