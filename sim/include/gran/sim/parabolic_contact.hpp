#pragma once
// Event times for particles that move on parabolas (constant acceleration between events), as
// in the "accelerated" heat bath. Lengths in sigma, times in sigma/v0, velocities in v0,
// accelerations in v0^2/sigma.
//
// Every function here is conservative in the direction that matters to an event-driven code:
// a contact is never reported late (a late contact means overlapping disks), and a cell-wall
// exit is reported at the outward crossing, never at a rounding-level inward one.

#include <Eigen/Core>

namespace gran::sim {

/// First time t in [0, horizon] at which two disks whose separation evolves as
///   dr(t) = dr + dv t + da t^2 / 2        (dr = r_2 - r_1, dv = v_2 - v_1, da = a_2 - a_1)
/// come into contact while approaching, i.e. |dr(t)| = sigma with |dr(t)| decreasing.
/// Returns +infinity when there is no such time in [0, horizon].
///
/// Pairs already in contact or overlapping (|dr| <= sigma, e.g. by rounding right after their
/// collision) count as colliding now (t = 0) only while approaching; if they are separating,
/// the next approach-contact after they part is returned.
///
/// The root of the quartic |dr(t)|^2 - sigma^2 = 0 is isolated by bracketing: the real roots of
/// its second derivative (a quadratic, stable closed form) split (0, horizon) into pieces on
/// which the first derivative is monotone, whose sign changes give the roots of the first
/// derivative (the cubic); those split it again into pieces on which the quartic itself is
/// monotone, and the first piece on which it falls to <= 0 holds the contact, refined by
/// safeguarded Newton. The time returned is the left end of the final bracket, where the disks
/// do not yet overlap. With da = 0 it is the ballistic stable root
///   t = (r^2 - sigma^2) / (-b + sqrt(b^2 - v^2 (r^2 - sigma^2))),   b = dr.dv < 0.
/// Preconditions: sigma > 0, horizon >= 0 (may be +infinity only if da = 0).
double first_contact_time_accelerated(const Eigen::Vector2d& dr, const Eigen::Vector2d& dv,
                                      const Eigen::Vector2d& da, double sigma, double horizon);

/// First time t >= 0 at which a coordinate leaves through a wall, where
///   s(t) = s + u t + b t^2 / 2
/// is its distance to the wall measured towards the inside (s >= 0 inside), u its inward
/// velocity and b its inward acceleration. Only an outward crossing (s' < 0) counts, so a
/// coordinate that sits a rounding error outside a wall it has just come in through is not sent
/// back. Returns 0 if s <= 0 and the coordinate is moving out, +infinity if it never leaves.
double wall_exit_time(double s, double u, double b);

/// Which wall of a cell a coordinate leaves through, and when.
struct CellExit {
  double time;    ///< [sigma/v0], +infinity if never
  int direction;  ///< -1 through the lower wall, +1 through the upper wall, 0 if never
};

/// Exit of the coordinate x(t) = x + v t + a t^2 / 2 from the interval [lower, upper].
CellExit cell_exit(double x, double v, double a, double lower, double upper);

/// The largest distance a particle with speed `speed` and acceleration magnitude `accel` can
/// move in `time`: speed t + accel t^2 / 2 (bounds the parabolic displacement for neighbour
/// lists and cells).
double max_displacement(double speed, double accel, double time);

/// The shortest time in which that particle can move `distance` (the inverse of
/// max_displacement, in the stable form 2 d / (speed + sqrt(speed^2 + 2 accel d))).
/// +infinity if speed = accel = 0.
double min_travel_time(double speed, double accel, double distance);

}  // namespace gran::sim
