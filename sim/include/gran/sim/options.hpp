#pragma once
// gran-sim's run options (CLI11): the one table that the command line, a --config file and the
// re-read of a stored configuration for --resume (resume.hpp) all go through, so the three read
// the same names.

#include <CLI/CLI.hpp>
#include <string>
#include <vector>

#include "gran/sim/simulation.hpp"

namespace gran::sim {

/// Name of the validators that only a new command line gets: a stored configuration was
/// accepted by the gran-sim that wrote it and is read back as it is.
inline constexpr const char* new_run_check = "new-run";

/// --seed: a decimal integer 0 .. 2^63 - 1, the range /parameters/seed (int64) holds exactly.
/// Returns what is wrong with `text`, or "".
inline std::string seed_problem(const std::string& text) {
  const std::string max = std::to_string(max_seed);
  const bool digits = !text.empty() && text.find_first_not_of("0123456789") == std::string::npos;
  const bool canonical = digits && (text.size() == 1 || text[0] != '0');  // no octal, no hex
  if (canonical && (text.size() < max.size() || (text.size() == max.size() && text <= max))) {
    return {};
  }
  return "expected an integer 0 .. " + max + " (2^63 - 1), found '" + text + "'";
}

/// A stop: a positive number (0 is refused rather than taken as "not given").
inline std::string stop_problem(const std::string& text) {
  double x = 0.0;
  if (CLI::detail::lexical_cast(text, x) && x > 0.0) return {};
  return "expected a positive number, found '" + text + "'";
}

inline void add_forcing_options(CLI::App& app, ForcingConfig& forcing) {
  app.add_option("--forcing", forcing.model,
                 "heat bath: none (undriven: elastic equilibrium or homogeneous cooling), "
                 "white-noise, accelerated, boltzmann")
      ->check(CLI::IsMember({"none", "white-noise", "accelerated", "boltzmann"}))
      ->capture_default_str();
  app.add_option("--kick", forcing.kick,
                 "white-noise: after every collision two other random particles each get a "
                 "kick of this speed dv [v0] in a random direction (or give "
                 "--target-temperature)");
  app.add_option("--target-temperature", forcing.target_temperature,
                 "white-noise: choose dv for this steady temperature [m v0^2]: mean-field "
                 "estimate, then short calibration runs of the same system until the steady "
                 "T is within 3 %; the chosen dv is stored as forcing/kick");
  app.add_flag("--remove-drift", forcing.remove_drift,
               "white-noise: make the two kicks of each collision equal and opposite, so the "
               "total momentum is conserved and the centre of mass does not drift (off by "
               "default: independent directions, V_cm random-walks; analyses subtract it)");
  app.add_option("--acceleration", forcing.acceleration,
                 "accelerated: magnitude a [v0^2/sigma] of every particle's constant "
                 "acceleration in a random direction");
  app.add_option("--redraw-probability", forcing.redraw_probability,
                 "accelerated: probability P (0 < P <= 1) that each partner of a collision gets "
                 "a fresh random direction of its acceleration after the collision; otherwise "
                 "it keeps it, so a direction lasts 1/P of the particle's collisions on "
                 "average; 1 = both partners always")
      ->capture_default_str();
  app.add_option("--bath-particles", forcing.bath_particles,
                 "boltzmann: number K of random particles given a fresh velocity after every "
                 "collision")
      ->capture_default_str();
  app.add_option("--bath-temperature", forcing.bath_temperature,
                 "boltzmann: temperature T_b [m v0^2] of the Maxwell-Boltzmann bath");
}

/// Adds every option of SimConfig to `app`; returns them (the options a --resume compares with
/// the stored run are those of this list that were given).
inline std::vector<CLI::Option*> add_run_options(CLI::App& app, SimConfig& c) {
  const auto first = app.get_options().size();
  app.add_option("--particles", c.particles, "number of disks N (or give --box)");
  app.add_option("--box", c.box,
                 "periodic square box side L [sigma] (or give --particles; N is "
                 "then rounded and the actual packing stored)");
  app.add_option("--packing", c.packing,
                 "area fraction nu = N pi sigma^2 / (4 L^2), 0 < nu < 0.9069")
      ->capture_default_str();
  app.add_option("--restitution", c.restitution,
                 "restitution model: paper (e(u) = 1 - B u^beta for u < v0, epsilon above), "
                 "constant (e = epsilon), elastic (e = 1)")
      ->check(CLI::IsMember({"paper", "constant", "elastic"}))
      ->capture_default_str();
  app.add_option("--epsilon", c.epsilon, "restitution at u >= v0, or the constant e [1], in [0, 1]")
      ->capture_default_str();
  app.add_option("--beta", c.beta, "exponent of the paper's e(u) [1], > 0")->capture_default_str();
  app.add_option("--v0", c.v0, "velocity scale of e(u) [v0 units], > 0")->capture_default_str();
  add_forcing_options(app, c.forcing);
  app.add_option("--frames", c.frames,
                 "stop after this many frames, frame 0 at t = 0 included, >= 1 (default 100 if "
                 "no other stop is given)")
      ->check(CLI::Validator(stop_problem, "> 0", new_run_check));
  app.add_option("--duration", c.duration, "stop after this simulated time [sigma/v0], > 0")
      ->check(CLI::Validator(stop_problem, "> 0", new_run_check));
  app.add_option("--collisions-per-particle", c.collisions_per_particle,
                 "stop at the first frame after this many collisions per particle (2 C / N), > 0")
      ->check(CLI::Validator(stop_problem, "> 0", new_run_check));
  app.add_option("--frame-interval", c.frame_interval, "time between frames [sigma/v0]")
      ->capture_default_str();
  app.add_option("--equilibrate", c.equilibrate,
                 "collisions per particle (2 C / N) run from the lattice start before frame 0")
      ->capture_default_str();
  app.add_option("--seed", c.seed,
                 "seed of every random stream (initial state, forcing), an integer 0 .. "
                 "9223372036854775807 (2^63 - 1)")
      ->check(CLI::Validator(seed_problem, "0 .. 2^63-1", new_run_check))
      ->capture_default_str();
  app.add_option("--initial-temperature", c.initial_temperature,
                 "initial temperature T0 per degree of freedom [m v0^2], > 0")
      ->capture_default_str();
  app.add_option("-o,--output", c.output,
                 "trajectory file to write (H5MD; name it .h5md, the extension MDAnalysis reads "
                 "as H5MD); an existing one is refused unless --overwrite is given");
  // Not stored in /parameters/config: replacing a file is an act, not a parameter of the run.
  app.add_flag("--overwrite", c.overwrite, "replace an existing -o file")->configurable(false);
  app.add_option("--collision-log", c.collision_log,
                 "per-collision log in /events/collisions: none, all, k (every k-th), or auto = "
                 "every k-th with k chosen for about 1e6 records (48 bytes each) from the "
                 "Enskog collision rate at the temperature of the recorded run: "
                 "--target-temperature if given, else the one equilibration reached")
      ->capture_default_str();
  app.add_flag("--check-overlaps", c.check_overlaps,
               "check every pair for overlaps at each frame (always on in Debug builds)");
  const std::vector<CLI::Option*> all = app.get_options();
  return {all.begin() + static_cast<std::ptrdiff_t>(first), all.end()};
}

}  // namespace gran::sim
