#pragma once
// gran-analyze info: what a trajectory file holds, for a person reading it.

#include <filesystem>
#include <ostream>

namespace gran::analysis {

/// Format, producer, resumptions, N, box, packing fraction, frames and time range, content,
/// forcing, restitution, seed, logged collisions, observables and the reader's warnings of
/// the file at `path`, one item a line. Throws formats::FormatError if it cannot be read.
void print_info(const std::filesystem::path& path, std::ostream& out);

}  // namespace gran::analysis
