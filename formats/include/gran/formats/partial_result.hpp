#pragma once
// Partial results (gran-analyze CMD --partial, gran-analyze merge): the samples an analysis
// accumulated over a part of the frames, before they are reduced to tables, so that parts run
// as separate jobs merge into the tables of one run over all their frames. The layout is in
// data-schema/results/partial.md:
//
//   /gran_partial              attrs kind (the analysis, e.g. "corr"), schema_version, creator,
//                              command (the analysis's arguments, one string each)
//   /gran_partial/provenance   as in a result file
//   /input<k>                  attrs source_file, source_frames (frames in it when read)
//     samples                  int64 [n]: the sample (frame) indices, increasing
//     series                   int64 [s]: samples per series
//     attributes/              scalars of the state (e.g. the method used)
//     arrays/<name>            float64 [n][width]: one row per sample

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "gran/formats/parameters.hpp"

namespace gran::formats {

/// One per-sample quantity: `width` values per sample, sample-major.
struct StateArray {
  std::string name;
  std::size_t width = 1;
  std::vector<double> values;  ///< samples x width
};

/// What one input file contributed to a part.
struct PartialInput {
  std::string source_file;
  std::int64_t source_frames = 0;
  std::vector<std::int64_t> samples;  ///< frame indices, increasing
  std::vector<std::size_t> series;    ///< samples per series
  std::vector<StateArray> arrays;
  Parameters attributes;
};

struct PartialResult {
  std::string kind;                  ///< the analysis: "corr", "structure", "vortex"
  std::vector<std::string> command;  ///< its arguments after the program name
  Parameters provenance;
  std::vector<PartialInput> inputs;
};

/// Writes `partial` to `path` (.h5), through a temporary renamed on success. Throws
/// std::invalid_argument for another extension, FormatError if it cannot be written.
void write_partial(const std::filesystem::path& path, const PartialResult& partial);

/// Reads a partial result; throws FormatError naming the file and the dataset for anything
/// that is not one (a finished result file is named as such).
[[nodiscard]] PartialResult read_partial(const std::filesystem::path& path);

}  // namespace gran::formats
