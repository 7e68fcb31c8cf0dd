#pragma once
// Parabolic flights for the "accelerated" (air-table) bath: the Accelerated motion policy
// (the concept MotionPolicy of motion.hpp). The root finding - the pair contact quartic and the
// cell-wall quadratic - is gran/sim/parabolic_contact.hpp; this file plugs it into the engine.
//
// Differences from Ballistic that the engine relies on:
//  - contact_time needs a finite horizon, so candidates are predicted only up to the
//    particle's next cell exit and a crossing triggers a full rescan
//    (partial_rescan_on_crossing = false);
//  - the engine books the work of the accelerations (the kinetic-energy change of free flight)
//    itself and keeps the accelerations in the frame checkpoint.

#include <Eigen/Core>
#include <cstdint>

#include "gran/sim/motion.hpp"
#include "gran/sim/parabolic_contact.hpp"

namespace gran::sim {

struct Accelerated {
  /// 64 bytes.
  struct Particle {
    double x, y;            ///< position at t, sigma
    double vx, vy;          ///< velocity at t, v0
    double t;               ///< local clock, sigma/v0
    std::uint32_t counter;  ///< velocity/acceleration changes since the frame
    CellPlace cell;
    double ax, ay;  ///< constant acceleration, v0^2/sigma
  };
  static constexpr bool accelerated = true;
  static constexpr bool partial_rescan_on_crossing = false;

  static void advance(Particle& p, double t) {
    const double dt = t - p.t;
    p.x += (p.vx + 0.5 * p.ax * dt) * dt;
    p.y += (p.vy + 0.5 * p.ay * dt) * dt;
    p.vx += p.ax * dt;
    p.vy += p.ay * dt;
    p.t = t;
  }
  static double x_at(const Particle& p, double t) {
    const double dt = t - p.t;
    return p.x + (p.vx + 0.5 * p.ax * dt) * dt;
  }
  static double y_at(const Particle& p, double t) {
    const double dt = t - p.t;
    return p.y + (p.vy + 0.5 * p.ay * dt) * dt;
  }
  static double vx_at(const Particle& p, double t) { return p.vx + p.ax * (t - p.t); }
  static double vy_at(const Particle& p, double t) { return p.vy + p.ay * (t - p.t); }
  static double ax(const Particle& p) { return p.ax; }
  static double ay(const Particle& p) { return p.ay; }

  static double contact_time(double dx, double dy, double dvx, double dvy, double dax, double day,
                             double sigma, double horizon) {
    return first_contact_time_accelerated(Eigen::Vector2d{dx, dy}, Eigen::Vector2d{dvx, dvy},
                                          Eigen::Vector2d{dax, day}, sigma, horizon);
  }
  static AxisExit cell_exit(double x, double v, double a, double lower, double upper) {
    const CellExit exit = gran::sim::cell_exit(x, v, a, lower, upper);
    return {exit.time, exit.direction};
  }
};
static_assert(MotionPolicy<Accelerated>);

}  // namespace gran::sim
