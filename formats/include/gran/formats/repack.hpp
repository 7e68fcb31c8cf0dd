#pragma once
// Repacking a gran trajectory with h5repack's filters and layouts, keeping the MDAnalysis view
// virtual. h5repack copies a virtual dataset as a plain one, and with some recipes (-f NONE, a
// filter or layout for a named dataset) crashes inside HDF5 on any file that has one. So the
// view's virtual datasets are left out of the copy h5repack reads and rebuilt in its result,
// which is checked as `validate` checks a file before it gets the output's name.

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "gran/formats/progress.hpp"

namespace gran::formats {

struct RepackRequest {
  std::filesystem::path input;
  std::filesystem::path output;
  /// h5repack's options, e.g. {"-f", "GZIP=9"}; no file names. -S (the free-space strategy)
  /// is gran's: it is always NONE, as in the files gran-sim writes (data-schema/on-disk.md).
  std::vector<std::string> h5repack_options;
  bool overwrite = false;    ///< replace an existing output
  ProgressOptions progress;  ///< of reading the input's and the result's frames to validate them
};

struct RepackSummary {
  std::size_t frames = 0;
  std::uintmax_t input_bytes = 0;
  std::uintmax_t output_bytes = 0;
  /// Per-frame series h5repack made contiguous or of fixed size (-l CONTI, -l COMPA):
  /// `gran-sim --resume` cannot append to them.
  std::vector<std::string> unextendible_series;
};

/// Writes `request.output`: the input's every object and attribute as h5repack writes them
/// with the given options, with the view rebuilt as gran-sim creates it. The output appears
/// only when complete and valid (built under `<output>.partial`, under the output's lock; the
/// input's lock is held too, so no gran-sim resumes it meanwhile).
/// Throws std::invalid_argument for a bad request (output = input, an existing output without
/// `overwrite`, a symbolic link as output, options h5repack refuses, no h5repack),
/// FormatError for an input that is not a valid gran trajectory or a result that fails
/// validation, OutputBusy if a writer holds either lock, and std::runtime_error if h5repack
/// fails otherwise.
RepackSummary repack_trajectory(const RepackRequest& request);

}  // namespace gran::formats
