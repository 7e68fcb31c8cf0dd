#pragma once
// gran-analyze movie: the selected frames of a trajectory, each drawn exactly as gran-analyze
// snapshot draws it (snapshot.hpp, same options), encoded by ffmpeg into an .mp4 or .gif.
// A colour map keeps one range over the whole movie, the 99th percentile of |value| in the
// first selected frame, so that a colour means the same velocity in every frame.

#include <cstddef>
#include <filesystem>
#include <iosfwd>
#include <string>

#include "gran/analysis/snapshot.hpp"
#include "gran/formats/progress.hpp"

namespace gran::analysis {

struct MovieConfig {
  std::filesystem::path input;
  std::string frames = ":";           ///< --frames start:stop:step (frame_range.hpp)
  std::string color = "sign-vx";      ///< --color sign-vx|vx|vy|speed, as snapshot
  int width = 800;                    ///< --width: box width in pixels, as snapshot
  double fps = 10.0;                  ///< --fps: movie frames per second of playback, > 0
  std::filesystem::path output;       ///< -o: .mp4 or .gif
  formats::ProgressOptions progress;  ///< --progress / --quiet (gran/formats/progress.hpp)
};

struct MovieSummary {
  std::size_t frames = 0;  ///< frames encoded
  SnapshotImage image;     ///< the picture of every frame (before any padding to even size)
};

/// Checks the options, the output name and that ffmpeg is on PATH before the file is read;
/// then draws and encodes. Throws std::invalid_argument for a bad option or a missing ffmpeg,
/// formats::FormatError for a bad file, std::runtime_error if ffmpeg fails (its messages
/// included; no file is left under the output name).
MovieSummary run_movie(const MovieConfig& config, std::ostream& summary);

}  // namespace gran::analysis
