#pragma once
// Reads gran's own trajectory files and H5MD files written by others (LAMMPS dump h5md,
// MDAnalysis H5MDWriter, ...). Layout checks happen at open; anything not understood is
// refused with a FormatError `file: /hdf5/path: expected X, found Y`.

#include <Eigen/Core>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "gran/formats/frame.hpp"
#include "gran/formats/parameters.hpp"

namespace gran::formats {

struct TrajectoryInfo {
  std::filesystem::path path;
  std::string h5md_version;     ///< e.g. "1.1"
  std::string schema_version;   ///< gran module version, empty for foreign files
  std::string creator;          ///< creator name and version
  std::string particles_group;  ///< e.g. "/particles/disks"
  int file_dimension = 2;       ///< 2, or 3 for quasi-2D files read with z dropped
  std::size_t particle_count = 0;
  std::size_t frame_count = 0;
  double first_time = 0.0;              ///< sigma / v0
  double last_time = 0.0;               ///< sigma / v0
  Eigen::Vector2d first_box{0.0, 0.0};  ///< sigma
  bool box_is_constant = true;
  bool has_velocity = false;
  bool has_image = false;
  double diameter = 1.0;            ///< sigma (1 when the file does not record it)
  std::size_t collision_count = 0;  ///< rows in /events/collisions (0 if absent)
  /// False for a file whose frames all carry one time (MDAnalysis' H5MDWriter writes 0 for a
  /// Universe without times): frame order is known, time differences are not.
  bool times_known = true;
  std::vector<std::string> warnings;  ///< e.g. quasi-2D conversion, float32 time
};

class TrajectoryReader {
 public:
  /// Opens and checks the layout. Throws FormatError.
  explicit TrajectoryReader(const std::filesystem::path& path);
  TrajectoryReader(TrajectoryReader&&) noexcept;
  TrajectoryReader& operator=(TrajectoryReader&&) noexcept;
  ~TrajectoryReader();

  [[nodiscard]] const TrajectoryInfo& info() const;
  [[nodiscard]] std::size_t frame_count() const;

  /// Reads frame `index` (0-based). Throws FormatError for an index out of range or for
  /// non-finite values in the frame.
  [[nodiscard]] Frame read_frame(std::size_t index) const;

  /// Frame times, sigma / v0, strictly increasing (checked at open), or all equal when
  /// info().times_known is false.
  [[nodiscard]] const std::vector<double>& times() const;

  [[nodiscard]] std::vector<std::string> observable_names() const;
  [[nodiscard]] bool has_observable(const std::string& name) const;
  /// One value per frame. Throws FormatError if absent or of the wrong length.
  [[nodiscard]] std::vector<double> observable(const std::string& name) const;

  /// The stored /parameters, plus the defaults of keys that earlier gran-sim versions did not
  /// write (forcing/redraw_probability = 1 in an accelerated run), so that an old file and a
  /// new one of the same run compare equal (--ensemble) and read alike.
  [[nodiscard]] Parameters parameters() const;
  [[nodiscard]] std::optional<ParameterValue> parameter(const std::string& key) const;

  [[nodiscard]] bool has_collision_log() const;
  /// Collision records with first <= row < last (clipped to the table).
  [[nodiscard]] std::vector<CollisionRecord> read_collisions(std::size_t first = 0,
                                                             std::size_t last = SIZE_MAX) const;

  /// Per-frame opaque producer state (empty if the file has no /checkpoint).
  [[nodiscard]] std::vector<std::uint64_t> checkpoint(std::size_t frame) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace gran::formats
