#include "result_files.hpp"

#include <unistd.h>

#include <system_error>

#include "gran/formats/error.hpp"
#include "gran/formats/version.hpp"
#include "hdf5_io.hpp"

namespace gran::formats::detail {

std::string creator() {
  return std::string("gran ") + software_version + " (" + git_commit + ")";
}

Handle create_file_as(const std::filesystem::path& temporary, const std::filesystem::path& shown) {
  try {
    return create_file(temporary);
  } catch (const FormatError&) {
    throw FormatError(shown.string(), "/",
                      "expected a writable location, found that the file cannot be created");
  }
}

void write_through_temporary(const std::filesystem::path& path,
                             const std::function<void(const std::filesystem::path&)>& write) {
  std::filesystem::path temporary = path;
  temporary += ".tmp-" + std::to_string(::getpid());
  try {
    write(temporary);
    std::error_code ec;
    std::filesystem::rename(temporary, path, ec);
    if (ec) {
      throw FormatError(path.string(), "/",
                        "expected to rename the finished file into place, found " + ec.message());
    }
  } catch (...) {
    std::error_code ignored;
    std::filesystem::remove(temporary, ignored);
    throw;
  }
}

}  // namespace gran::formats::detail
