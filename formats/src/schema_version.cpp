// The schema version this build writes (data-schema/CHANGELOG.md).

#include <string>

#include "gran/formats/validation.hpp"
#include "layout.hpp"

namespace gran::formats {

std::string schema_version() {
  return std::to_string(layout::schema_major) + "." + std::to_string(layout::schema_minor);
}

}  // namespace gran::formats
