#pragma once
// gran-sim's command-line / config-file options (CLI11). Shared by the fresh-run parse and the
// re-parse of a stored configuration for --resume, so both read the same names. Issue 4 adds
// its bath options in add_forcing_options.

#include <CLI/CLI.hpp>
#include <string>

#include "gran/sim/simulation.hpp"

namespace gran::sim::app {

/// Options that are not part of the stored run configuration.
struct SessionOptions {
  std::string resume;
  bool quiet = false;
};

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
                 "acceleration; its direction is redrawn for both partners after a collision");
  app.add_option("--bath-particles", forcing.bath_particles,
                 "boltzmann: number K of random particles given a fresh velocity after every "
                 "collision")
      ->capture_default_str();
  app.add_option("--bath-temperature", forcing.bath_temperature,
                 "boltzmann: temperature T_b [m v0^2] of the Maxwell-Boltzmann bath");
}

inline void add_run_options(CLI::App& app, SimConfig& c) {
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
                 "stop after this many frames, frame 0 at t = 0 included (default 100 if no "
                 "other stop is given)");
  app.add_option("--duration", c.duration, "stop after this simulated time [sigma/v0]");
  app.add_option("--collisions-per-particle", c.collisions_per_particle,
                 "stop at the first frame after this many collisions per particle (2 C / N)");
  app.add_option("--frame-interval", c.frame_interval, "time between frames [sigma/v0]")
      ->capture_default_str();
  app.add_option("--equilibrate", c.equilibrate,
                 "collisions per particle (2 C / N) run from the lattice start before frame 0")
      ->capture_default_str();
  app.add_option("--seed", c.seed, "seed of every random stream (initial state, forcing)")
      ->capture_default_str();
  app.add_option("--initial-temperature", c.initial_temperature,
                 "initial temperature T0 per degree of freedom [m v0^2], > 0")
      ->capture_default_str();
  app.add_option("-o,--output", c.output, "trajectory file to write (H5MD, .h5)");
  app.add_option("--collision-log", c.collision_log,
                 "per-collision log in /events/collisions: none, all, k (every k-th), or auto = "
                 "every k-th with k chosen for about 1e6 records (48 bytes each) from the "
                 "Enskog collision rate at T0 - a driven run that heats up logs more")
      ->capture_default_str();
  app.add_flag("--check-overlaps", c.check_overlaps,
               "check every pair for overlaps at each frame (always on in Debug builds)");
}

}  // namespace gran::sim::app
