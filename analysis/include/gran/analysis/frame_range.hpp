#pragma once
// Frame selections written as Python-style slices, `start:stop:step` (the --frames option).

#include <cstddef>
#include <string>
#include <vector>

namespace gran::analysis {

/// A parsed `start:stop:step` selection. Empty fields take defaults (0, end, 1); negative
/// start/stop count from the end as in Python. "5" alone selects frame 5.
struct FrameRange {
  long start = 0;
  long stop = 0;
  long step = 1;
  bool has_start = false;
  bool has_stop = false;

  /// Parses `text`; throws std::invalid_argument naming --frames on malformed input or step <= 0.
  static FrameRange parse(const std::string& text);

  /// The selected frame indices of a file with `frame_count` frames. Throws
  /// std::invalid_argument (naming the range and the frame count) if the selection is empty or
  /// reaches outside the file.
  [[nodiscard]] std::vector<std::size_t> indices(std::size_t frame_count) const;

  [[nodiscard]] std::string to_string() const;
};

}  // namespace gran::analysis
