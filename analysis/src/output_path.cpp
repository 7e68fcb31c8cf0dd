#include "gran/analysis/output_path.hpp"

#include <stdexcept>
#include <string>
#include <system_error>

namespace gran::analysis {

void check_output_path(const std::filesystem::path& path) {
  const std::string ext = path.extension().string();
  if (ext != ".h5" && ext != ".csv") {
    throw std::invalid_argument("-o: expected a file name ending in .h5 (HDF5) or .csv, found '" +
                                path.string() + "'");
  }
  check_output_directory(path);
}

void check_output_directory(const std::filesystem::path& path) {
  const std::filesystem::path directory =
      path.has_parent_path() ? path.parent_path() : std::filesystem::path(".");
  std::error_code error;
  if (!std::filesystem::is_directory(directory, error)) {
    throw std::invalid_argument("-o " + path.string() + ": expected an existing directory '" +
                                directory.string() + "', found none");
  }
}

}  // namespace gran::analysis
