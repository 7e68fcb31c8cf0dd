#pragma once
// Private to gran::formats: a Parameters map <-> an HDF5 group of scalar datasets.

#include <hdf5.h>

#include <string>

#include "gran/formats/parameters.hpp"

namespace gran::formats::detail {

/// Writes each entry as a scalar dataset below `group` (int64, float64 or variable-length UTF-8
/// string); a '/' in a key makes subgroups.
void write_parameters(hid_t group, const Parameters& parameters);

/// Writes each entry as an attribute of `object` (keys used verbatim as attribute names).
void write_parameter_attributes(hid_t object, const Parameters& parameters);

/// Reads every scalar (or one-element) dataset and every attribute below `group`, recursively,
/// keyed by the path relative to `group`. Integers -> int64, floats -> double, strings -> string;
/// arrays and other types are skipped.
Parameters read_parameters(hid_t group);

}  // namespace gran::formats::detail
