#include "gran/analysis/frame_interval.hpp"

#include <cmath>
#include <limits>
#include <sstream>
#include <vector>

#include "gran/formats/error.hpp"

namespace gran::analysis {

double equal_frame_interval(const formats::TrajectoryReader& reader, const std::string& option) {
  const std::string file = reader.info().path.string();
  const std::string dataset = reader.info().particles_group + "/position/time";
  if (!reader.info().times_known) {
    throw formats::FormatError(
        file, dataset,
        "expected frame times for " + option + ", found one time for every frame (times unknown)");
  }
  const std::vector<double>& t = reader.times();
  if (t.size() < 2) return std::numeric_limits<double>::quiet_NaN();
  const double dt = (t.back() - t.front()) / static_cast<double>(t.size() - 1);
  for (std::size_t k = 1; k < t.size(); ++k) {
    const double step = t[k] - t[k - 1];
    if (std::abs(step - dt) > 1e-6 * dt) {
      std::ostringstream what;
      what << "expected equally spaced frame times for " << option << ", found an interval of "
           << step << " sigma/v0 between frames " << k - 1 << " and " << k << " (mean " << dt
           << ")";
      throw formats::FormatError(file, dataset, what.str());
    }
  }
  return dt;
}

}  // namespace gran::analysis
