#pragma once
// One gran-sim run from a configuration: validate, build (or restore) the state, equilibrate,
// record frames at fixed time intervals into the H5MD trajectory, stop. The app parses its
// options into SimConfig and makes one call.
//
// Units: sigma = 1 (diameter), m = 1 (mass), v0 = 1 (restitution velocity scale); times in
// sigma/v0, temperatures in m v0^2 per degree of freedom.

#include <csignal>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>

#include "gran/sim/forcing_factory.hpp"

namespace gran::sim {

/// The largest seed: /parameters/seed is an int64, so every seed it can hold exactly.
inline constexpr std::uint64_t max_seed = (std::uint64_t{1} << 63) - 1;

struct SimConfig {
  // System: exactly one of particles / box (the other follows from packing).
  std::int64_t particles = 0;  ///< N; 0 = derive from box and packing
  double box = 0.0;            ///< L, sigma; 0 = derive from particles and packing
  double packing = 0.5;        ///< nu = N pi sigma^2 / (4 L^2), in (0, 0.9069)

  std::string restitution = "paper";  ///< paper | constant | elastic
  double epsilon = 0.7;               ///< e for u >= v0 (paper) or the constant e, in [0, 1]
  double beta = 0.75;                 ///< exponent of the paper's e(u), > 0
  double v0 = 1.0;                    ///< velocity scale of e(u), v0 units, > 0

  ForcingConfig forcing;

  // Stop: at most one of frames / duration / collisions_per_particle (default 100 frames).
  std::int64_t frames = 0;             ///< frames written, including frame 0 at t = 0
  double duration = 0.0;               ///< simulated time to cover, sigma/v0
  double collisions_per_particle = 0;  ///< 2 C / N after equilibration (each collision counts
                                       ///< for both partners)
  double frame_interval = 1.0;         ///< sigma/v0, > 0
  double equilibrate = 100.0;          ///< collisions per particle before frame 0, >= 0

  std::uint64_t seed = 1;            ///< 0 .. max_seed
  double initial_temperature = 1.0;  ///< T0, m v0^2, > 0

  std::filesystem::path output;        ///< the trajectory file (H5MD, named .h5md)
  bool overwrite = false;              ///< a fresh run may replace an existing output file
  std::string collision_log = "auto";  ///< auto | none | all | k (every k-th collision)
#ifdef NDEBUG
  bool check_overlaps = false;
#else
  bool check_overlaps = true;  ///< on by default in Debug builds
#endif

  // Provenance, stored under /parameters.
  std::string command_line;
  std::string config_text;  ///< the effective configuration as TOML
};

/// The derived system size: N, L and the actual packing fraction.
struct SystemSize {
  std::int64_t particles = 0;
  double box = 0.0;
  double packing = 0.0;
};

/// Checks every parameter before any work. Throws std::invalid_argument whose message names
/// the option (e.g. "--packing: expected 0 < nu < 0.9069 (close packing), found 0.95").
SystemSize validate(const SimConfig& config);

/// validate() without the check of -o (gran-sim --estimate writes no file).
SystemSize validate_parameters(const SimConfig& config);

/// The collisions of the recorded part of `config` at the Enskog collision rate (Henderson's
/// contact value) at `temperature` [m v0^2], or exactly those of --collisions-per-particle.
double enskog_collisions(const SimConfig& config, const SystemSize& size, double temperature);

/// Collision-log stride for `config`: 0 = none, 1 = all, k = every k-th. "auto" aims at about
/// 1e6 records from the Enskog collision rate (Henderson's contact value) at `temperature`
/// [m v0^2]: a fresh run passes the calibrated --target-temperature if given, else the
/// temperature its equilibration reached (the steady state, not T0).
std::int64_t collision_log_stride(const SimConfig& config, const SystemSize& size,
                                  double temperature);

struct Progress {
  std::int64_t frame = 0;         ///< frames written
  std::int64_t frames_total = 0;  ///< 0 if the stop is by collisions
  double time = 0.0;              ///< simulated time, sigma/v0
  std::int64_t collisions = 0;    ///< since frame 0
  double collisions_per_second = 0.0;
  double eta_seconds = -1.0;  ///< < 0 if unknown
  bool equilibrating = false;
};

struct RunControl {
  /// Non-zero when a signal asked to stop: the run abandons the frame in progress (checked
  /// every 2^18 engine events) and returns with the finished frames in the file.
  const volatile std::sig_atomic_t* interrupt = nullptr;
  /// Called after every frame written but the last, after every 10 collisions per particle of
  /// the equilibration, and within a frame about once a second of wall time (never if empty).
  std::function<void(const Progress&)> progress;
  /// One-line notes for the user (never if empty): the kick calibration of
  /// --target-temperature, and when the recorded temperature stops drifting.
  std::function<void(const std::string&)> message;
};

struct RunSummary {
  std::int64_t frames_written = 0;  ///< frames in the file at the end
  std::int64_t collisions = 0;      ///< since frame 0 (including before a resume)
  double wall_seconds = 0.0;
  double collisions_per_second = 0.0;  ///< over this call's recorded part
  int interrupted_by = 0;              ///< the signal number if stopped by one, else 0
  std::string collapse;          ///< non-empty: stopped by inelastic collapse (the message); the
                                 ///< frame in progress was discarded, the finished ones are kept
  std::size_t engine_bytes = 0;  ///< heap memory of the engine
  std::string nothing_to_do;     ///< non-empty: a resume found the file at its stop and wrote
                                 ///< nothing (the message says so and how to extend the run)
};

/// A fresh run of `config` into config.output, holding the output's lock (formats::OutputLock)
/// from before anything is written until the file is closed. Refuses (std::invalid_argument
/// naming the option) a seed above max_seed, an existing output without config.overwrite, a
/// symbolic link as the output and an output another gran-sim holds locked (naming its pid and
/// host); removes a `.partial` of the output left by a gran-sim killed before frame 0 and says
/// so. A write the system refuses (a full disk) throws formats::WriteError, with every frame
/// completed before it kept in the file.
RunSummary run_simulation(const SimConfig& config, const RunControl& control = {});

/// Continues the run stored in `path` from its last complete frame. `config` must be the
/// stored configuration (see stored_run in resume.hpp), optionally with a changed stop; the
/// result is bit-for-bit what the uninterrupted run would have written. A stop the file has
/// reached writes nothing (RunSummary::nothing_to_do); one it is past is refused
/// (std::invalid_argument naming the stop option), and so is a file another gran-sim holds
/// locked (std::invalid_argument naming --resume and the holder).
RunSummary resume_simulation(const std::filesystem::path& path, const SimConfig& config,
                             const RunControl& control = {});

}  // namespace gran::sim
