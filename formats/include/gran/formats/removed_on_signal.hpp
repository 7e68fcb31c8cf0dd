#pragma once
// Files that must not outlive an interrupted command: gran-analyze's SIGINT and SIGTERM end
// the process at once (nothing unwinds), so a command that writes an unfinished file beside
// its output (movie's ffmpeg output, repack's copies) arms their removal for that moment.

#include <filesystem>
#include <vector>

namespace gran::formats {

/// While it lives, SIGINT and SIGTERM first remove `paths` (at most four), then take their
/// previous action. One at a time per process.
class RemovedOnSignal {
 public:
  explicit RemovedOnSignal(const std::vector<std::filesystem::path>& paths);
  RemovedOnSignal(const RemovedOnSignal&) = delete;
  RemovedOnSignal& operator=(const RemovedOnSignal&) = delete;
  ~RemovedOnSignal();
};

}  // namespace gran::formats
