#include "gran/sim/resume.hpp"

#include <charconv>
#include <cstdint>
#include <functional>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <system_error>

#include "gran/formats/error.hpp"
#include "gran/formats/parameter_keys.hpp"
#include "gran/formats/resume_records.hpp"
#include "gran/formats/trajectory_reader.hpp"
#include "gran/sim/options.hpp"

namespace gran::sim {

namespace {

template <class T>
std::optional<T> typed(const formats::Parameters& p, const std::string& key) {
  const auto it = p.find(key);
  if (it == p.end() || !std::holds_alternative<T>(it->second)) return std::nullopt;
  return std::get<T>(it->second);
}

/// How a given option combines with the stored run.
enum class Rule {
  must_match,  ///< physics or recording: equal to the stored value or refused
  stop,        ///< replaces the stored stop
  adds,        ///< --check-overlaps: on if given now or stored
  output,      ///< -o: the resumed file itself or refused
  fresh_only,  ///< --overwrite: refused
};

struct OptionRule {
  std::string_view name;
  Rule rule;
  /// The value as the user would write it; empty for "not given" (0 where 0 means that).
  std::function<std::string(const SimConfig&)> value;
};

/// The shortest text that reads back as `x`.
std::string exact(double x) {
  char text[32];
  const auto end = std::to_chars(text, text + sizeof text, x).ptr;
  return {text, end};
}

/// `x` as written, or empty where 0 means "not given".
std::string optional_number(double x) {
  return x == 0.0 ? std::string() : exact(x);
}

const std::vector<OptionRule>& option_rules() {
  using C = const SimConfig&;
  static const std::vector<OptionRule> rules = {
      {"--particles", Rule::must_match,
       [](C c) { return c.particles == 0 ? std::string() : std::to_string(c.particles); }},
      {"--box", Rule::must_match, [](C c) { return optional_number(c.box); }},
      {"--packing", Rule::must_match, [](C c) { return exact(c.packing); }},
      {"--restitution", Rule::must_match, [](C c) { return c.restitution; }},
      {"--epsilon", Rule::must_match, [](C c) { return exact(c.epsilon); }},
      {"--beta", Rule::must_match, [](C c) { return exact(c.beta); }},
      {"--v0", Rule::must_match, [](C c) { return exact(c.v0); }},
      {"--forcing", Rule::must_match, [](C c) { return c.forcing.model; }},
      {"--kick", Rule::must_match, [](C c) { return optional_number(c.forcing.kick); }},
      {"--target-temperature", Rule::must_match,
       [](C c) { return optional_number(c.forcing.target_temperature); }},
      {"--remove-drift", Rule::must_match,
       [](C c) { return std::string(c.forcing.remove_drift ? "true" : "false"); }},
      {"--acceleration", Rule::must_match,
       [](C c) { return optional_number(c.forcing.acceleration); }},
      {"--redraw-probability", Rule::must_match,
       [](C c) { return exact(c.forcing.redraw_probability); }},
      {"--bath-particles", Rule::must_match,
       [](C c) { return std::to_string(c.forcing.bath_particles); }},
      {"--bath-temperature", Rule::must_match,
       [](C c) { return optional_number(c.forcing.bath_temperature); }},
      {"--frame-interval", Rule::must_match, [](C c) { return exact(c.frame_interval); }},
      {"--equilibrate", Rule::must_match, [](C c) { return exact(c.equilibrate); }},
      {"--seed", Rule::must_match, [](C c) { return std::to_string(c.seed); }},
      {"--initial-temperature", Rule::must_match, [](C c) { return exact(c.initial_temperature); }},
      {"--collision-log", Rule::must_match, [](C c) { return c.collision_log; }},
      {"--frames", Rule::stop, nullptr},
      {"--duration", Rule::stop, nullptr},
      {"--collisions-per-particle", Rule::stop, nullptr},
      {"--check-overlaps", Rule::adds, nullptr},
      {"--output", Rule::output, nullptr},
      {"--overwrite", Rule::fresh_only, nullptr},
  };
  return rules;
}

const OptionRule& rule_of(const std::string& name) {
  for (const OptionRule& r : option_rules()) {
    if (r.name == name) return r;
  }
  throw std::logic_error(name + ": an option without a --resume rule");
}

}  // namespace

StoredStop latest_stop(const formats::Parameters& parameters, const std::string& file) {
  // A continuation killed while writing its record may lack its stop: take the latest
  // complete one.
  for (std::size_t k = formats::resume_count(parameters); k >= 1; --k) {
    const std::string prefix = formats::resume_prefix(k);
    const auto frames = typed<std::int64_t>(parameters, prefix + std::string(stop_frames_key));
    const auto collisions = typed<double>(parameters, prefix + std::string(stop_collisions_key));
    if (frames && collisions) return {*frames, *collisions};
  }
  const auto frames = typed<std::int64_t>(parameters, std::string(stop_frames_key));
  const auto collisions = typed<double>(parameters, std::string(stop_collisions_key));
  if (!frames || !collisions) {
    throw formats::FormatError(file, "/parameters/" + std::string(stop_frames_key),
                               "expected the stored stop (stop/frames int64 and "
                               "stop/collisions_per_particle float64), found none");
  }
  return {*frames, *collisions};
}

SimConfig parse_stored_config(const std::string& text, const std::string& file) {
  SimConfig stored;
  CLI::App reparse;
  for (CLI::Option* option : add_run_options(reparse, stored)) {
    try {
      option->get_validator(new_run_check)->active(false);
    } catch (const CLI::OptionNotFound&) {  // this option has no such check
    }
  }
  // gran-sim versions before the seed check stored the seed they were given, and read "-1" as
  // 2^64 - 1 (strtoull's wrap, which CLI11 2.1 kept and 2.4 refuses): read it as they did.
  reparse.get_option("--seed")->transform(CLI::Validator(
      [](std::string& seed) {
        std::uint64_t magnitude = 0;
        const char* end = seed.data() + seed.size();
        // Only a whole negative decimal in range is wrapped; anything else is left for the
        // option's conversion to refuse, naming it (a damaged file's text included).
        if (seed.size() > 1 && seed[0] == '-') {
          const auto [stop, error] = std::from_chars(seed.data() + 1, end, magnitude);
          if (stop == end && error == std::errc{})
            seed = std::to_string(std::uint64_t{0} - magnitude);
        }
        return std::string{};
      },
      ""));
  // Keys the table no longer has (options of earlier versions, gran-sim's own --resume and
  // --quiet) are passed over, on every CLI11: 2.4 hands them on as extras, 2.1 drops them.
  reparse.allow_extras(true);
  std::istringstream in(text);
  try {
    reparse.parse_from_stream(in);
  } catch (const CLI::ParseError& e) {
    throw formats::FormatError(
        file, "/parameters/config",
        std::string("expected a gran-sim configuration, found: ") + e.what());
  }
  return stored;
}

std::string stored_config(const std::filesystem::path& path) {
  formats::TrajectoryReader reader(path);
  const auto value = reader.parameter(std::string(formats::parameter_keys::config));
  if (!value || !std::holds_alternative<std::string>(*value)) {
    throw formats::FormatError(path.string(), "/parameters/config",
                               "expected the gran-sim configuration (string), found none");
  }
  return std::get<std::string>(*value);
}

SimConfig stored_run(const std::filesystem::path& path) {
  SimConfig stored = parse_stored_config(stored_config(path), path.string());
  const StoredStop stop = latest_stop(formats::TrajectoryReader(path).parameters(), path.string());
  stored.frames = stop.frames;
  stored.duration = 0.0;
  stored.collisions_per_particle = stop.frames > 0 ? 0.0 : stop.collisions_per_particle;
  stored.output = path;
  stored.overwrite = false;
  return stored;
}

SimConfig merge_resume_options(const SimConfig& stored, const ResumeRequest& request) {
  const SimConfig& given = request.given;
  const std::string file = request.file.string();
  SimConfig merged = stored;
  bool stop_given = false;
  for (const std::string& name : request.given_options) {
    const OptionRule& rule = rule_of(name);
    switch (rule.rule) {
      case Rule::must_match: {
        const std::string now = rule.value(given), then = rule.value(stored);
        if (now != then) {
          throw std::invalid_argument(
              name + " " + now + ": the run in " + file +
              (then.empty() ? " was set up without " + name : " has " + name + " " + then) +
              "; leave " + name +
              " out to continue that run, or start a new run without "
              "--resume");
        }
        break;
      }
      case Rule::stop:
        stop_given = true;
        break;
      case Rule::adds:
        merged.check_overlaps = stored.check_overlaps || given.check_overlaps;
        break;
      case Rule::output:
        if (std::filesystem::absolute(given.output).lexically_normal() !=
            std::filesystem::absolute(request.file).lexically_normal()) {
          throw std::invalid_argument("-o " + given.output.string() +
                                      ": --resume continues the run in " + file +
                                      " and writes nowhere else; leave -o out");
        }
        break;
      case Rule::fresh_only:
        throw std::invalid_argument("--overwrite: --resume appends to " + file +
                                    " and never replaces it; leave --overwrite out");
    }
  }
  if (stop_given) {
    merged.frames = given.frames;
    merged.duration = given.duration;
    merged.collisions_per_particle = given.collisions_per_particle;
  }
  merged.output = request.file;
  merged.overwrite = false;
  merged.command_line = given.command_line;
  return merged;
}

RunSummary resume_simulation(const ResumeRequest& request, const RunControl& control) {
  return resume_simulation(request.file, merge_resume_options(stored_run(request.file), request),
                           control);
}

}  // namespace gran::sim
