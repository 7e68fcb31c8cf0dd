#include "gran/formats/trajectory_size.hpp"

#include <zlib.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <stdexcept>
#include <vector>

#include "layout.hpp"

namespace gran::formats {

namespace {

/// Bytes of `count` elements of `element_size` bytes after HDF5's shuffle filter and deflate at
/// the writer's level 4, in chunks of `chunk_elements`.
double stored_bytes(const void* data, std::size_t count, std::size_t element_size,
                    std::size_t chunk_elements) {
  const auto* bytes = static_cast<const unsigned char*>(data);
  double total = 0.0;
  std::vector<unsigned char> shuffled;
  std::vector<unsigned char> compressed;
  for (std::size_t first = 0; first < count; first += chunk_elements) {
    const std::size_t n = std::min(chunk_elements, count - first);
    shuffled.resize(n * element_size);
    for (std::size_t i = 0; i < n; ++i) {
      for (std::size_t b = 0; b < element_size; ++b) {
        shuffled[b * n + i] = bytes[(first + i) * element_size + b];
      }
    }
    uLongf size = compressBound(static_cast<uLong>(shuffled.size()));
    compressed.resize(size);
    if (compress2(compressed.data(), &size, shuffled.data(), static_cast<uLong>(shuffled.size()),
                  4) != Z_OK) {
      throw std::runtime_error("trajectory size: zlib refused to compress a sample frame");
    }
    total += static_cast<double>(size);
  }
  return total;
}

/// HDF5's own bytes beyond the data: object headers, attributes, /parameters, chunk indices
/// and the space its page-aligned writes leave unused. A file starts with about 143 kB of them,
/// 27 kB more with a collision log; every frame adds about 180 B (the index entries of its
/// particle and checkpoint chunks) and every 1024 logged collisions about 400 B (those of a
/// chunk of each column). Measured with h5stat -S on gran-sim's files (HDF5 1.10, N = 200 to
/// 28192, 2 to 600 frames).
constexpr double metadata_bytes = 143e3;
constexpr double collision_table_metadata_bytes = 27e3;
constexpr double frame_metadata_bytes = 180.0;
constexpr double collision_chunk_metadata_bytes = 400.0;

double rounded_up(double rows, double chunk) {
  return std::ceil(rows / chunk) * chunk;
}

}  // namespace

double TrajectorySize::file_bytes(std::int64_t frames, double collisions) const {
  const auto f = static_cast<double>(frames);
  const double series_chunk = static_cast<double>(layout::series_chunk_rows);
  const double collision_chunk = static_cast<double>(layout::collision_chunk_rows);
  const double collision_rows =
      collision_row_bytes > 0.0 ? rounded_up(std::max(collisions, 1.0), collision_chunk) : 0.0;
  return fixed_bytes + f * particle_frame_bytes +
         rounded_up(std::max(f, 1.0), series_chunk) * series_row_bytes +
         collision_rows * (collision_row_bytes + collision_chunk_metadata_bytes / collision_chunk);
}

TrajectorySize trajectory_size(const TrajectoryHeader& header, const Frame& sample) {
  const std::size_t n = header.particle_count;
  if (sample.position.size() != n || sample.velocity.size() != n || sample.image.size() != n) {
    throw std::invalid_argument(
        "trajectory size: the sample frame has not N positions, "
        "velocities and image counters");
  }
  const std::size_t chunk = 2 * std::min<std::size_t>(n, layout::max_particles_per_chunk);
  TrajectorySize size;
  // mass, diameter, radius (float64) and species (int32) per particle.
  size.fixed_bytes = metadata_bytes +
                     (header.collision_log ? collision_table_metadata_bytes : 0.0) +
                     static_cast<double>(n) * (3 * 8 + 4);
  size.particle_frame_bytes =
      stored_bytes(sample.position.data(), 2 * n, sizeof(double), chunk) +
      stored_bytes(sample.velocity.data(), 2 * n, sizeof(double), chunk) +
      stored_bytes(sample.image.data(), 2 * n, sizeof(std::int32_t), chunk) +
      8.0 * static_cast<double>(header.checkpoint_words) + frame_metadata_bytes;
  // step (int64), time, two box edges, the observables (float64) and the checksums (4 uint64).
  size.series_row_bytes = 8.0 * (1 + 1 + 2 + static_cast<double>(header.observables.size()) +
                                 static_cast<double>(layout::checksum_columns));
  // time, approach and relative speed, restitution, impulse (float64) and the pair (2 int32).
  size.collision_row_bytes = header.collision_log ? 5 * 8 + 2 * 4 : 0.0;
  return size;
}

}  // namespace gran::formats
