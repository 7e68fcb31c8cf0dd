#pragma once
// Names, units and meanings of the frame-synchronous series under /observables that gran-sim
// writes and the analyses read. data-schema/ documents the same list; a test keeps them equal.
//
// Two kinds of series, both one value per frame:
//  - instantaneous: the state at the frame time;
//  - interval_*: accumulated over the interval (t[k-1], t[k]] that ends at frame k; zero at the
//    first frame. Sums over any set of frames are therefore sums over the union of intervals.

#include <array>
#include <string_view>

namespace gran::formats::observables {

struct Spec {
  std::string_view name;
  std::string_view unit;  ///< reduced units: sigma, m, v0 (documented, not an HDF5 attribute)
  std::string_view meaning;
};

inline constexpr Spec kinetic_energy{"kinetic_energy", "m v0^2",
                                     "total kinetic energy sum_i m |v_i|^2 / 2 at the frame"};
inline constexpr Spec temperature{
    "temperature", "m v0^2",
    "granular temperature per degree of freedom, (1/2N) sum_i m |v_i - V_cm|^2, V_cm subtracted"};
inline constexpr Spec mean_velocity_x{"mean_velocity_x", "v0", "centre-of-mass velocity, x"};
inline constexpr Spec mean_velocity_y{"mean_velocity_y", "v0", "centre-of-mass velocity, y"};
inline constexpr Spec interval_duration{"interval_duration", "sigma/v0",
                                        "length of the interval ending at this frame"};
inline constexpr Spec interval_collisions{"interval_collisions", "1",
                                          "number of binary collisions in the interval"};
inline constexpr Spec interval_sum_approach_speed{
    "interval_sum_approach_speed", "v0", "sum over collisions of the normal approach speed u"};
inline constexpr Spec interval_sum_restitution_approach_speed{
    "interval_sum_restitution_approach_speed", "v0", "sum over collisions of e(u) * u"};
inline constexpr Spec interval_sum_virial{"interval_sum_virial", "m v0 sigma",
                                          "sum over collisions of sigma * |dp| (virial pressure)"};
inline constexpr Spec interval_sum_relative_speed_squared{
    "interval_sum_relative_speed_squared", "v0^2",
    "sum over collisions of |v_1 - v_2|^2 before the collision"};
inline constexpr Spec interval_thermal_energy_integral{
    "interval_thermal_energy_integral", "m v0^2 sigma/v0",
    "time integral of sum_i m |v_i - V_cm|^2 / 2 over the interval (V_cm subtracted)"};
inline constexpr Spec interval_energy_dissipated{
    "interval_energy_dissipated", "m v0^2",
    "kinetic energy lost in collisions, sum m (1 - e^2) u^2 / 4"};
inline constexpr Spec interval_energy_injected{
    "interval_energy_injected", "m v0^2",
    "kinetic energy put in by the forcing (kicks, bath draws, work of accelerations)"};

/// Every series gran-sim writes, in the order it writes them.
inline constexpr std::array all{kinetic_energy,
                                temperature,
                                mean_velocity_x,
                                mean_velocity_y,
                                interval_duration,
                                interval_collisions,
                                interval_sum_approach_speed,
                                interval_sum_restitution_approach_speed,
                                interval_sum_virial,
                                interval_sum_relative_speed_squared,
                                interval_thermal_energy_integral,
                                interval_energy_dissipated,
                                interval_energy_injected};

}  // namespace gran::formats::observables
