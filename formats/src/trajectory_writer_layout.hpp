#pragma once
// Private to gran::formats: the pieces TrajectoryWriter::create() assembles a new file from.

#include <hdf5.h>

#include <string>
#include <string_view>
#include <vector>

#include "gran/formats/trajectory_writer.hpp"

namespace gran::formats::writer_layout {

/// Path of an element of the primary group, e.g. element("position/value").
std::string element(std::string_view name);
/// /h5md (version, author, creator) and /h5md/modules/gran (schema and software version).
void write_h5md_metadata(hid_t file, const TrajectoryHeader& header);
/// A `box` group with `dimension` and all-periodic `boundary` attributes.
void write_box_group(hid_t parent, int dimension);
/// The primary 2D group /particles/disks with empty extendible series and the fixed arrays.
void create_primary(hid_t file, const TrajectoryHeader& header);
/// The datasets of the 3D view /particles/trajectory (its group must exist).
void create_view(hid_t file, std::size_t n);
/// Makes each value dataset of the view virtual again where it is not (h5repack copies a
/// virtual dataset as a plain one, which a resume would leave at the old frame count); returns
/// the datasets rebuilt.
std::vector<std::string> restore_view(hid_t file, std::size_t n);
void create_observables(hid_t file, const std::vector<ObservableDeclaration>& declarations);
void create_collision_table(hid_t file);

}  // namespace gran::formats::writer_layout
