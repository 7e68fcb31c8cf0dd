// gran-analyze info: a human summary of one trajectory file.

#include "gran/analysis/info.hpp"

#include <cmath>
#include <numbers>
#include <ostream>
#include <sstream>
#include <string>
#include <vector>

#include "gran/formats/parameter_keys.hpp"
#include "gran/formats/resume_records.hpp"
#include "gran/formats/trajectory_reader.hpp"

namespace gran::analysis {

namespace {

namespace keys = gran::formats::parameter_keys;
using gran::formats::Parameters;
using gran::formats::ParameterValue;

std::string text_of(const ParameterValue& value) {
  std::ostringstream out;
  std::visit([&](const auto& v) { out << v; }, value);
  return out.str();
}

/// "name = value" for each key present, comma-separated.
std::string listed(const Parameters& p,
                   std::initializer_list<std::pair<const char*, std::string_view>> items) {
  std::string text;
  for (const auto& [label, key] : items) {
    const auto it = p.find(std::string(key));
    if (it == p.end()) continue;
    text += (text.empty() ? "" : ", ") + std::string(label) + " = " + text_of(it->second);
  }
  return text;
}

}  // namespace

void print_info(const std::filesystem::path& path, std::ostream& out) {
  const gran::formats::TrajectoryReader reader(path);
  const gran::formats::TrajectoryInfo& info = reader.info();
  const Parameters p = reader.parameters();
  const auto get = [&](std::string_view key) -> std::string {
    const auto it = p.find(std::string(key));
    return it == p.end() ? std::string() : text_of(it->second);
  };
  out << path.string() << '\n';
  out << "  format:       H5MD " << info.h5md_version
      << (info.schema_version.empty() ? ", foreign file (no gran module)"
                                      : ", gran schema " + info.schema_version)
      << '\n';
  out << "  producer:     " << (info.creator.empty() ? "(not recorded)" : info.creator) << '\n';
  // gran-sim --resume records each continuation (resume_records.hpp).
  const auto recorded = [&](const std::string& key) {
    const std::string value = get(key);
    return value.empty() ? std::string("(not recorded)") : value;
  };
  for (std::size_t k = 1; k <= gran::formats::resume_count(p); ++k) {
    const std::string record = gran::formats::resume_prefix(k);
    out << "  resumed:      from frame " << recorded(record + "first_frame") << " by gran-sim "
        << recorded(record + "software") << " on " << recorded(record + "date") << '\n';
  }
  out << "  particles:    N = " << info.particle_count << " in " << info.particles_group
      << " (dimension " << info.file_dimension << "), diameter " << info.diameter << " sigma\n";
  out << "  box:          " << info.first_box.x() << " x " << info.first_box.y() << " sigma"
      << (info.box_is_constant ? " (constant)" : " (changes; first frame shown)") << '\n';
  const std::string nu = get(keys::packing_fraction);
  const double area = info.first_box.x() * info.first_box.y();
  const double computed = static_cast<double>(info.particle_count) * std::numbers::pi *
                          info.diameter * info.diameter / 4.0 / area;
  out << "  packing:      nu = "
      << (nu.empty() ? std::to_string(computed) + " (from N, sigma, L)" : nu) << '\n';
  out << "  frames:       " << info.frame_count;
  if (info.frame_count > 0) {
    out << ", t = " << info.first_time << " .. " << info.last_time << " sigma/v0";
  }
  out << '\n';
  out << "  content:      " << (info.has_velocity ? "positions, velocities" : "positions only")
      << (info.has_image ? ", image counters" : "") << '\n';
  const std::string forcing = get(keys::forcing_model);
  if (!forcing.empty()) {
    const std::string constants =
        listed(p, {{"kick", keys::forcing_kick},
                   {"acceleration", keys::forcing_acceleration},
                   {"redraw probability", keys::forcing_redraw_probability},
                   {"bath temperature", keys::forcing_bath_temperature},
                   {"bath particles", keys::forcing_bath_particles}});
    out << "  forcing:      " << forcing << (constants.empty() ? "" : " (" + constants + ")")
        << '\n';
  }
  const std::string restitution = get(keys::restitution_model);
  if (!restitution.empty()) {
    const std::string constants = listed(p, {{"epsilon", keys::restitution_epsilon},
                                             {"beta", keys::restitution_beta},
                                             {"v0", keys::restitution_v0}});
    out << "  restitution:  " << restitution << (constants.empty() ? "" : " (" + constants + ")")
        << '\n';
  }
  const std::string seed = get(keys::seed);
  if (!seed.empty()) out << "  seed:         " << seed << '\n';
  if (reader.has_collision_log()) {
    const std::string every = get(keys::collision_log_every);
    out << "  collisions:   " << info.collision_count << " logged"
        << (every.empty() ? "" : " (every " + every + ")") << '\n';
  } else {
    out << "  collisions:   not logged\n";
  }
  const std::vector<std::string> observables = reader.observable_names();
  if (!observables.empty()) {
    out << "  observables:  ";
    for (std::size_t k = 0; k < observables.size(); ++k) out << (k ? ", " : "") << observables[k];
    out << '\n';
  }
  for (const std::string& warning : info.warnings) out << "  warning:      " << warning << '\n';
}

}  // namespace gran::analysis
