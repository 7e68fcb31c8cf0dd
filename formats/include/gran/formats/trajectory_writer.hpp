#pragma once
// Writes gran's standardized trajectory HDF5 (H5MD 1.1 + the gran module; see data-schema/).
// Every frame is flushed to disk before write_frame returns, so a killed writer leaves a file
// holding every completed frame.

#include <Eigen/Core>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "gran/formats/frame.hpp"
#include "gran/formats/parameters.hpp"

namespace gran::formats {

/// A frame-synchronous observable series to create under /observables/<name>.
struct ObservableDeclaration {
  std::string name;
  std::string unit;     ///< reduced units; stored as a `gran_unit` attribute (see data-schema/)
  std::string meaning;  ///< one line, stored as a `description` attribute
};

/// What is fixed for the whole file.
struct TrajectoryHeader {
  std::size_t particle_count = 0;
  double diameter = 1.0;  ///< sigma; the same for every particle
  double mass = 1.0;      ///< m; the same for every particle
  std::vector<ObservableDeclaration> observables;
  Parameters parameters;  ///< written once under /parameters
  std::string creator_name = "gran";
  std::string creator_version;  ///< software version and git commit
  std::string author_name = "gran user";
  bool collision_log = false;        ///< create the extendible /events/collisions table
  std::size_t checkpoint_words = 0;  ///< width of the per-frame /checkpoint/state series
  /// false: the frames' image counters are unknown (a converted source without them). The
  /// image element is then written as zeros marked gran_unknown = 1, which readers take as
  /// no image counters, so that nothing unwraps positions with made-up counters.
  bool image_counters_known = true;
};

class TrajectoryWriter {
 public:
  /// Creates (or truncates) `path` and writes the fixed metadata. Throws FormatError naming the
  /// file if it cannot be created. The file is written as `<path>.partial` and appears under
  /// `path` once its first frame is complete; a writer closed before any frame removes it.
  static TrajectoryWriter create(const std::filesystem::path& path, const TrajectoryHeader& header);

  /// Reopens a file written by create() to append frames after its first `keep_frames` frames;
  /// later frames and collision records with time > that frame's time are discarded (used by
  /// gran-sim --resume).
  static TrajectoryWriter reopen(const std::filesystem::path& path, std::size_t keep_frames);

  TrajectoryWriter(TrajectoryWriter&&) noexcept;
  TrajectoryWriter& operator=(TrajectoryWriter&&) noexcept;
  ~TrajectoryWriter();

  /// Appends one frame. `observable_values` follows header.observables order; `checkpoint`
  /// has header.checkpoint_words entries (opaque state the producer needs to resume exactly).
  void write_frame(const Frame& frame, std::span<const double> observable_values,
                   std::span<const std::uint64_t> checkpoint = {});

  /// Appends collision records (requires header.collision_log). Buffered; flushed with the next
  /// frame at the latest.
  void append_collisions(std::span<const CollisionRecord> records);

  /// Adds entries to /parameters and flushes them before returning (gran-sim --resume records
  /// who continued the run, and from which frame). Throws FormatError naming
  /// /parameters/<key> if a key is there already.
  void add_parameters(const Parameters& parameters);

  [[nodiscard]] std::size_t frames_written() const;
  [[nodiscard]] const std::filesystem::path& path() const;

  /// Flushes and closes; further calls throw. Also done by the destructor.
  void close();

 private:
  struct Impl;
  explicit TrajectoryWriter(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace gran::formats
