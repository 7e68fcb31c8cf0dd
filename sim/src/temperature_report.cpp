#include "temperature_report.hpp"

#include <cstdio>
#include <vector>

#include "gran/formats/observables.hpp"
#include "gran/formats/trajectory_reader.hpp"
#include "gran/sim/steady_state.hpp"

namespace gran::sim {

std::string temperature_report(const std::filesystem::path& trajectory) {
  namespace obs = formats::observables;
  const formats::TrajectoryReader reader(trajectory);
  const std::vector<double> integral =
      reader.observable(std::string(obs::interval_thermal_energy_integral.name));
  const std::vector<double> duration = reader.observable(std::string(obs::interval_duration.name));
  const auto n = static_cast<double>(reader.info().particle_count);
  SteadyStateDetector detector;
  for (std::size_t k = 1; k < integral.size() && k < duration.size(); ++k) {
    if (duration[k] > 0.0) detector.accumulate(integral[k] / duration[k] / n);
  }
  if (detector.size() < 20) return "";
  const SteadyState steady = detector.result();
  char line[300];
  if (steady.steady) {
    const std::size_t frame = steady.first_frame + 1;  // interval k ends at frame k
    std::snprintf(line, sizeof line,
                  "temperature steady from frame %zu on: T = %.6g +- %.2g (V_cm subtracted)%s",
                  frame, steady.mean, steady.error,
                  frame > 1 ? "; discard the frames before it (gran-analyze --frames START:) or "
                              "equilibrate longer (--equilibrate)"
                            : "");
  } else {
    std::snprintf(line, sizeof line,
                  "temperature still drifting over the recorded frames (last half: T = %.6g +- "
                  "%.2g): equilibrate longer (--equilibrate) before recording",
                  steady.mean, steady.error);
  }
  return line;
}

}  // namespace gran::sim
