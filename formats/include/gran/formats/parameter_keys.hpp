#pragma once
// Keys under /parameters that gran-sim writes and analyses read (see data-schema/). A key with
// '/' is a subgroup path. Units in brackets.

#include <string_view>

namespace gran::formats::parameter_keys {

inline constexpr std::string_view particles = "particles";                ///< N (int)
inline constexpr std::string_view box = "box";                            ///< L [sigma]
inline constexpr std::string_view packing_fraction = "packing_fraction";  ///< nu, actual
inline constexpr std::string_view diameter = "diameter";                  ///< sigma [sigma] = 1
inline constexpr std::string_view mass = "mass";                          ///< m [m] = 1
inline constexpr std::string_view restitution_model =
    "restitution/model";  ///< paper|constant|elastic
inline constexpr std::string_view restitution_epsilon = "restitution/epsilon";  ///< e for u >= v0
inline constexpr std::string_view restitution_beta = "restitution/beta";
inline constexpr std::string_view restitution_v0 = "restitution/v0";  ///< [v0]
inline constexpr std::string_view forcing_model =
    "forcing/model";  ///< none|white-noise|accelerated|boltzmann
inline constexpr std::string_view forcing_kick = "forcing/kick";  ///< dv [v0]
inline constexpr std::string_view forcing_acceleration =
    "forcing/acceleration";  ///< a [v0^2/sigma]
/// accelerated: P [1], the probability that a partner's direction is redrawn after a collision
/// (schema 1.6). A file without it is read as P = 1 (see TrajectoryReader::parameters).
inline constexpr std::string_view forcing_redraw_probability = "forcing/redraw_probability";
inline constexpr std::string_view forcing_bath_temperature =
    "forcing/bath_temperature";                                                       ///< [m v0^2]
inline constexpr std::string_view forcing_bath_particles = "forcing/bath_particles";  ///< K (int)
inline constexpr std::string_view forcing_remove_drift = "forcing/remove_drift";      ///< 0|1 (int)
/// --target-temperature T [m v0^2] the kick was calibrated for (absent if dv was given)
inline constexpr std::string_view forcing_target_temperature = "forcing/target_temperature";
inline constexpr std::string_view initial_temperature = "initial_temperature";  ///< T0 [m v0^2]
inline constexpr std::string_view equilibrate = "equilibrate";        ///< collisions per particle
inline constexpr std::string_view frame_interval = "frame_interval";  ///< [sigma/v0]
inline constexpr std::string_view seed = "seed";                      ///< int
inline constexpr std::string_view collision_log_every = "collision_log/every";  ///< 0 = none
inline constexpr std::string_view software_version = "software/version";
inline constexpr std::string_view software_git_commit = "software/git_commit";
inline constexpr std::string_view command_line = "command_line";  ///< the full invocation
inline constexpr std::string_view config = "config";  ///< the effective config file text (TOML)
/// gran-sim --resume, once per continuation k = 1, 2, ...: resume/<k>/first_frame (int, the
/// first frame it wrote), software (version + commit), command_line, date (UTC, ISO 8601),
/// stop/frames and stop/collisions_per_particle (the stops it ran to).
inline constexpr std::string_view resume = "resume";

}  // namespace gran::formats::parameter_keys
