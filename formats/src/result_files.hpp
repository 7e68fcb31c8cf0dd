#pragma once
// Private to gran::formats: what the writers of analysis files (results, partial results)
// share: the creator stamp, creating the HDF5 file under the name the user gave, and writing
// through a temporary name renamed into place when complete.

#include <filesystem>
#include <functional>
#include <string>

#include "hdf5_handles.hpp"

namespace gran::formats::detail {

/// "gran <version> (<commit>)": the creator attribute of every file gran writes besides
/// trajectories.
std::string creator();

/// Creates the HDF5 file `temporary`; a failure is reported as FormatError naming `shown`
/// (the -o the user gave, not the temporary name).
Handle create_file_as(const std::filesystem::path& temporary, const std::filesystem::path& shown);

/// write(temporary) then renames the temporary onto `path`; on any failure the temporary is
/// removed and the exception passed on, so `path` is either the finished file or untouched.
void write_through_temporary(const std::filesystem::path& path,
                             const std::function<void(const std::filesystem::path&)>& write);

}  // namespace gran::formats::detail
