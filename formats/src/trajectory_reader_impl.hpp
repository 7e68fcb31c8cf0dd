#pragma once
// Private to gran::formats: TrajectoryReader's state, shared by trajectory_reader.cpp (the
// public calls) and trajectory_reader_layout.cpp (recognising and checking a file's layout).

#include <Eigen/Core>
#include <cstdint>
#include <sstream>
#include <string>
#include <vector>

#include "gran/formats/error.hpp"
#include "gran/formats/trajectory_reader.hpp"
#include "hdf5_io.hpp"

namespace gran::formats {

namespace reader_detail {

inline std::string str(std::string_view s) {
  return std::string(s);
}
inline std::string num(std::size_t v) {
  return std::to_string(v);
}
inline std::string real(double v) {
  std::ostringstream out;
  out.precision(17);
  out << v;
  return out.str();
}

/// One time-dependent element: the value dataset and its own step/time datasets.
struct Element {
  std::string path;  ///< group path, e.g. /particles/disks/position
  detail::Handle value;
  std::vector<hsize_t> shape;
};

}  // namespace reader_detail

struct TrajectoryReader::Impl {
  TrajectoryInfo info;
  std::string file_name;
  detail::Handle file;
  std::string group;  ///< particles group path
  bool own_file = false;

  reader_detail::Element position, velocity, image;
  bool edges_time_dependent = false;
  std::vector<Eigen::Vector2d> boxes;  ///< per frame (or one entry for a fixed box)
  double z_value = 0.0;                ///< dimension 3 only: the constant z of the first frame
  bool warned_wrap = false;

  std::vector<double> times;
  std::vector<std::int64_t> steps;

  /// /checksums/frame of the complete frames, 4 words a frame (empty: a file without them).
  std::vector<std::uint64_t> checksums;
  [[nodiscard]] bool checksummed() const { return !checksums.empty(); }
  /// Collision rows written with frames 0..k (checksum column 2).
  [[nodiscard]] std::uint64_t collision_rows_until(std::size_t k) const {
    return checksums[4 * k + 2];
  }

  [[noreturn]] void fail(const std::string& hdf5_path, const std::string& what) const {
    throw FormatError(file_name, hdf5_path, what);
  }

  void open_h5md();
  void choose_particles_group();
  void open_box(hsize_t& frames);
  reader_detail::Element open_element(const std::string& name, bool required,
                                      H5T_class_t expected_class);
  void read_sampling(const reader_detail::Element& e, std::vector<double>& t,
                     std::vector<std::int64_t>& s, bool& float32_time) const;
  void check_same_sampling(const reader_detail::Element& e, std::size_t frames) const;
  void check_times();
  void read_box_rows(hid_t edges, const std::string& path, std::size_t frames);
  void read_diameter();
  /// True for files gran-sim wrote (their physics is promised in full).
  bool simulated() const;
  void check_physics_at_open();
  /// Schema 1.3 and later: the checksum rows; their first column against the small series.
  void read_checksums(std::size_t frames);
  /// The observables' values against what data-schema promises (finite; for gran-sim files
  /// T > 0, interval durations > 0 after the first frame, ...) and their checksums.
  void check_observables();
  /// One collision row against data-schema (finite, pair indices distinct and below N, ...).
  void check_collision(const CollisionRecord& record, std::uint64_t row) const;
  void check_frame(const Frame& frame, std::size_t index) const;
  void check_z(const std::vector<double>& xyz, std::size_t frame, const std::string& path) const;
};

}  // namespace gran::formats
