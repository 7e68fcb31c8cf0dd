#pragma once
// Private to gran::formats: the HDF5 paths of gran's own trajectory layout (data-schema/).

#include <string_view>

namespace gran::formats::layout {

/// Schema version written by this build; the reader refuses a newer major version.
inline constexpr int schema_major = 1;
inline constexpr int schema_minor = 6;

inline constexpr std::string_view module_group = "/h5md/modules/gran";
inline constexpr std::string_view particles_root = "/particles";
inline constexpr std::string_view primary_name = "disks";
inline constexpr std::string_view primary = "/particles/disks";
inline constexpr std::string_view view_name = "trajectory";
inline constexpr std::string_view view = "/particles/trajectory";
inline constexpr std::string_view observables = "/observables";
inline constexpr std::string_view collisions = "/events/collisions";
inline constexpr std::string_view checkpoint_state = "/checkpoint/state";
inline constexpr std::string_view parameters = "/parameters";
/// Per-frame checksums (schema 1.3; data-schema/on-disk.md, "Checksums"): uint64 [F][4].
inline constexpr std::string_view frame_checksums = "/checksums/frame";
inline constexpr unsigned long long checksum_columns = 4;
/// The first schema version whose files carry /checksums/frame (the reader requires it there).
inline constexpr int checksums_since_minor = 3;

/// Columns of /events/collisions (parallel 1-D datasets, `pair` is [C][2]).
inline constexpr std::string_view collision_time = "time";
inline constexpr std::string_view collision_pair = "pair";
inline constexpr std::string_view collision_approach_speed = "approach_speed";
inline constexpr std::string_view collision_relative_speed = "relative_speed";
inline constexpr std::string_view collision_restitution = "restitution";
inline constexpr std::string_view collision_impulse = "impulse";

/// Rows per chunk of the small per-frame series (step, time, edges, observables) and of the
/// collision columns: stored uncompressed so a partly filled chunk is rewritten in place.
inline constexpr unsigned long long series_chunk_rows = 512;
inline constexpr unsigned long long collision_chunk_rows = 1024;
/// Particle arrays are chunked one frame at a time, at most this many particles per chunk.
inline constexpr unsigned long long max_particles_per_chunk = 65536;

}  // namespace gran::formats::layout
