#pragma once
// The common shape of gran's calculations, in the manner of freud's compute objects: a compute
// object is built from its configuration (which it validates), takes plain data one sample at
// a time (a formats::Frame, a pair of frames, a block of logged collisions), keeps the
// per-sample sums it needs, and reduces them on demand to values with block-average error
// bars. It never touches a file, so the CLI (trajectory_pass.hpp) and a binding that feeds
// numpy arrays get the same numbers from the same code.
//
//   accumulate(sample)         adds one sample (C::Sample)
//   samples()                  samples kept so far
//   series()                   samples per series: one series, or one per seed after append()
//   append(other)              adds another object's samples as a further series; blocks never
//                              straddle two series (blocks_within in block_average.hpp), so the
//                              errors of an ensemble of seeds combine the scatter within each
//                              seed with the scatter between seeds
//   append(other, continued)   adds them to the last series instead: the samples of one file
//                              accumulated in pieces (threads, partial results) join into the
//                              object one pass over them all would have built
//   result(blocks)             the averages and their errors from `blocks` blocks per series
//                              (or result(), where the blocks are fixed by the samples)
//   state() / restore(state)   the kept samples as plain arrays (a partial result on disk)
//   reset()                    forgets every sample
//
// Every result is a function of the per-sample sums in sample order only, so an object joined
// from pieces gives the same bits as one that accumulated every sample itself.

#include <concepts>
#include <cstddef>
#include <span>
#include <string>
#include <vector>

#include "gran/formats/parameters.hpp"
#include "gran/formats/partial_result.hpp"

namespace gran::analysis {

/// How append() joins another object's samples: as a further series (another seed), or
/// continuing the last series (a later piece of the same seed).
enum class Series { separate, continued };

/// One per-sample quantity of a compute object's state (formats/partial_result.hpp).
using formats::StateArray;

/// The samples a compute object keeps, as plain arrays: what a partial result stores.
struct ComputeState {
  std::vector<std::size_t> series;  ///< samples per series
  std::vector<StateArray> arrays;   ///< each of series-sum x width values
  formats::Parameters attributes;   ///< anything else the results need (e.g. the method used)

  [[nodiscard]] std::size_t samples() const;
  /// The array `name`; throws std::invalid_argument naming it if missing or not of
  /// samples() x `width` values.
  [[nodiscard]] const StateArray& array(const std::string& name, std::size_t width) const;
  /// attributes[key] as text or as a number; throws std::invalid_argument naming it if it is
  /// missing or of the other kind.
  [[nodiscard]] std::string text(const std::string& key) const;
  [[nodiscard]] double number(const std::string& key) const;
};

/// Appends the series lengths `more` to `series` as append(other, how) says.
void join_series(std::vector<std::size_t>& series, std::span<const std::size_t> more, Series how);

template <class C>
concept ComputeObject = requires(C& c, const C& other, const typename C::Sample& sample,
                                 const ComputeState& state, std::size_t blocks) {
  c.accumulate(sample);
  c.append(other);
  c.append(other, Series::continued);
  c.reset();
  c.restore(state);
  { other.state() } -> std::same_as<ComputeState>;
  { other.samples() } -> std::convertible_to<std::size_t>;
  { other.series() } -> std::convertible_to<std::vector<std::size_t>>;
  requires requires {
    other.result(blocks);
  } || requires {
    other.result();
  };
};

}  // namespace gran::analysis
