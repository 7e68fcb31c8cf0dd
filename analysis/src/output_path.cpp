#include "gran/analysis/output_path.hpp"

#include <stdexcept>
#include <string>

namespace gran::analysis {

void check_output_extension(const std::filesystem::path& path) {
  const std::string ext = path.extension().string();
  if (ext != ".h5" && ext != ".csv") {
    throw std::invalid_argument("-o: expected a file name ending in .h5 (HDF5) or .csv, found '" +
                                path.string() + "'");
  }
}

}  // namespace gran::analysis
