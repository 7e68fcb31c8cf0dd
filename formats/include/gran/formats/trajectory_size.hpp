#pragma once
// How big a trajectory file TrajectoryWriter writes (its layout, data-schema/README.md): for
// gran-sim --estimate, before a run.

#include <cstddef>
#include <cstdint>

#include "gran/formats/frame.hpp"
#include "gran/formats/trajectory_writer.hpp"

namespace gran::formats {

/// The bytes of a file as the writer lays it out, in parts.
struct TrajectorySize {
  /// Metadata (HDF5 object headers, /h5md, /parameters, the empty series' first chunks' index)
  /// and the per-particle constants (mass, diameter, radius, species).
  double fixed_bytes = 0.0;
  /// One frame's positions, velocities and image counters, shuffled and deflated as the writer
  /// stores them (one chunk of at most 65536 particles each), its checkpoint and the index
  /// entries of its chunks.
  double particle_frame_bytes = 0.0;
  /// One row of every per-frame series (step, time, box edges, observables, checksums): stored
  /// uncompressed in chunks of 512 rows, allocated a chunk at a time.
  double series_row_bytes = 0.0;
  /// One row of /events/collisions (time, pair, approach and relative speed, restitution,
  /// impulse), uncompressed in chunks of 1024 rows (each with its index entries); 0 without a
  /// collision log.
  double collision_row_bytes = 0.0;

  /// The file with `frames` frames and `collisions` logged collisions.
  [[nodiscard]] double file_bytes(std::int64_t frames, double collisions) const;
};

/// The layout of a file with `header`, its frames compressing as `sample` does (positions,
/// velocities and image counters of `header.particle_count` particles).
[[nodiscard]] TrajectorySize trajectory_size(const TrajectoryHeader& header, const Frame& sample);

}  // namespace gran::formats
