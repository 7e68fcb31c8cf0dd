#pragma once
// Definitions of Engine<Motion> (gran/sim/engine.hpp). Included by engine.cpp, which
// instantiates Engine<Ballistic>; the accelerated bath instantiates Engine<Accelerated> from
// its own .cpp the same way.

#include <algorithm>
#include <cmath>
#include <sstream>
#include <string>

#include "gran/sim/collision_rule.hpp"
#include "gran/sim/engine.hpp"
#include "gran/sim/error.hpp"
#include "gran/sim/motion.hpp"

namespace gran::sim {

template <MotionPolicy Motion>
Engine<Motion>::Engine(EngineSetup setup, Forcing& forcing)
    : restitution_(setup.restitution),
      forcing_(&forcing),
      rng_(setup.forcing_rng),
      log_every_(setup.collision_log_every),
      log_phase_(setup.collision_log_phase),
      check_overlaps_(setup.check_overlaps) {
  const std::size_t n = setup.position.size();
  if (n < 2) throw SimulationError("need at least 2 particles, found " + std::to_string(n));
  if (n > static_cast<std::size_t>(INT32_MAX / 2)) throw SimulationError("too many particles");
  if (setup.velocity.size() != n) {
    throw SimulationError("expected " + std::to_string(n) + " velocities, found " +
                          std::to_string(setup.velocity.size()));
  }
  if (!setup.image.empty() && setup.image.size() != n) {
    throw SimulationError("expected " + std::to_string(n) + " image counters, found " +
                          std::to_string(setup.image.size()));
  }
  if (!setup.acceleration.empty()) {
    if (!Motion::accelerated) {
      throw SimulationError("accelerations given for ballistic motion");
    }
    if (setup.acceleration.size() != n) {
      throw SimulationError("expected " + std::to_string(n) + " accelerations, found " +
                            std::to_string(setup.acceleration.size()));
    }
  }
  if (!(setup.box > 0.0) || !std::isfinite(setup.box)) {
    throw SimulationError("box side must be positive and finite");
  }
  grid_ = CellGrid(setup.box, n, 1.0);
  half_box_ = 0.5 * setup.box;
  hot_.resize(n);
  image_.assign(n, Eigen::Vector2i::Zero());
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Vector2d& r = setup.position[i];
    const Eigen::Vector2d& v = setup.velocity[i];
    if (!r.allFinite() || !v.allFinite()) {
      throw SimulationError("particle " + std::to_string(i) + ": non-finite position or velocity");
    }
    if (r.x() < 0.0 || r.x() >= setup.box || r.y() < 0.0 || r.y() >= setup.box) {
      throw SimulationError("particle " + std::to_string(i) + ": position outside [0, L)");
    }
    Record& p = hot_[i];
    p = Record{};
    p.x = r.x();
    p.y = r.y();
    p.vx = v.x();
    p.vy = v.y();
    p.t = 0.0;
    if constexpr (Motion::accelerated) {
      if (!setup.acceleration.empty()) {
        p.ax = setup.acceleration[i].x();
        p.ay = setup.acceleration[i].y();
      }
    }
    if (!setup.image.empty()) image_[i] = setup.image[i];
  }
  id_.resize(n);
  slot_.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    id_[i] = static_cast<std::int32_t>(i);
    slot_[i] = static_cast<std::int32_t>(i);
  }
  calendar_.reset(n);
  set_look_ahead(setup.look_ahead);
  rebuild();
  check_overlaps();
}

template <MotionPolicy Motion>
void Engine<Motion>::set_look_ahead(LookAhead mode) {
  look_ahead_.enable(mode == LookAhead::on ||
                     (mode == LookAhead::automatic && hot_.size() > look_ahead_threshold));
}

template <MotionPolicy Motion>
void Engine<Motion>::start_forcing() {
  in_start_ = true;
  now_ = 0.0;
  forcing_->start(*this);
  in_start_ = false;
  changed_.clear();
  rebuild();
}

template <MotionPolicy Motion>
void Engine<Motion>::run_until(double t) {
  std::int64_t events = 0;
  const std::int64_t first = stats_.collisions;
  while (calendar_.next_time() <= t) {
    process_next();
    if (progress_ && (++events & ((1 << 18) - 1)) == 0) progress_(stats_.collisions - first, now_);
  }
  synchronise(t);
}

template <MotionPolicy Motion>
double Engine<Motion>::run_collisions(std::int64_t count) {
  const std::int64_t first = stats_.collisions;
  const std::int64_t target = first + count;
  std::int64_t events = 0;
  while (stats_.collisions < target) {
    if (!std::isfinite(calendar_.next_time())) {
      throw SimulationError("no further events: every particle is at rest");
    }
    process_next();
    if (progress_ && (++events & ((1 << 18) - 1)) == 0) progress_(stats_.collisions - first, now_);
  }
  const double t = now_;
  synchronise(t);
  return t;
}

template <MotionPolicy Motion>
void Engine<Motion>::process_next() {
  const EventCalendar::Entry top = look_ahead_.on_pop();
  now_ = top.time;
  const std::int32_t i = top.index;
  const Record& a = hot_[static_cast<std::size_t>(i)];
  if (a.t_collision != top.time) {
    process_crossing(i);
    return;
  }
  const std::int32_t j = a.partner;
  if (hot_[static_cast<std::size_t>(j)].counter != a.partner_counter) {
    ++stats_.stale_events;
    look_ahead_.on_stale();
    predict(i);
    look_ahead_.on_predicted();
    look_ahead_.on_event_end();
    return;
  }
  process_collision(i, j);
}

template <MotionPolicy Motion>
void Engine<Motion>::process_collision(std::int32_t i, std::int32_t j) {
  Particle& a = hot_[static_cast<std::size_t>(i)];
  Particle& b = hot_[static_cast<std::size_t>(j)];
  Motion::advance(a, now_);
  Motion::advance(b, now_);
  look_ahead_.on_collision();
  const double box = grid_.box();
  double dx = b.x - a.x;
  double dy = b.y - a.y;
  if (dx > half_box_) {
    dx -= box;
  } else if (dx < -half_box_) {
    dx += box;
  }
  if (dy > half_box_) {
    dy -= box;
  } else if (dy < -half_box_) {
    dy += box;
  }
  const double inverse_r = 1.0 / std::sqrt(dx * dx + dy * dy);
  const double kx = dx * inverse_r;
  const double ky = dy * inverse_r;
  const double gx = a.vx - b.vx;
  const double gy = a.vy - b.vy;
  if (gx * kx + gy * ky <= 0.0) {
    // A rounding-level grazing contact that is already separating: no impulse.
    predict(i);
    return;
  }
  roll_aggregates(now_);
  const CollisionOutcome out = apply_collision(a.vx, a.vy, b.vx, b.vy, kx, ky, restitution_);
  kinetic_ -= out.energy_loss;
  if constexpr (Motion::accelerated) {
    kinetic_rate_ += out.impulse * ((b.ax - a.ax) * kx + (b.ay - a.ay) * ky);
  }
  const double g2 = gx * gx + gy * gy;
  tally_.collisions += 1;
  tally_.sum_approach_speed += out.approach_speed;
  tally_.sum_restitution_speed += out.restitution * out.approach_speed;
  tally_.sum_virial += out.impulse;  // sigma = 1
  tally_.sum_relative_speed_squared += g2;
  tally_.energy_dissipated += out.energy_loss;
  ++a.counter;
  ++b.counter;
  ++stats_.collisions;
  ++log_phase_;
  if (log_every_ > 0 && log_phase_ % log_every_ == 0) {
    log_.push_back(formats::CollisionRecord{now_, id_[static_cast<std::size_t>(i)],
                                            id_[static_cast<std::size_t>(j)], out.approach_speed,
                                            std::sqrt(g2), out.restitution, out.impulse});
  }
  look_ahead_.on_forcing(*forcing_, rng_);
  forcing_->after_collision(*this, static_cast<std::size_t>(i), static_cast<std::size_t>(j));
  predict(i);
  look_ahead_.on_predicted();
  predict(j);
  look_ahead_.on_predicted();
  if (!changed_.empty()) repredict_changed(i, j);
}

template <MotionPolicy Motion>
void Engine<Motion>::process_crossing(std::int32_t i) {
  Record& a = hot_[static_cast<std::size_t>(i)];
  Motion::advance(a, now_);
  const int axis = a.cell.exit_axis();
  const int direction = a.cell.exit_direction();
  const int m = grid_.cells_per_side();
  int cx = a.cell.column();
  int cy = a.cell.row();
  grid_.remove(cy * m + cx, i);
  int& c = axis == 0 ? cx : cy;
  double& coordinate = axis == 0 ? a.x : a.y;
  int& image =
      axis == 0 ? image_[static_cast<std::size_t>(i)].x() : image_[static_cast<std::size_t>(i)].y();
  if (direction > 0) {
    if (c == m - 1) {
      c = 0;
      coordinate -= grid_.box();
      ++image;
    } else {
      ++c;
    }
  } else {
    if (c == 0) {
      c = m - 1;
      coordinate += grid_.box();
      --image;
    } else {
      --c;
    }
  }
  a.cell.set_cell(cx, cy);
  grid_.insert(cy * m + cx, i);
  ++stats_.cell_crossings;
  look_ahead_.on_crossing();
  if constexpr (Motion::partial_rescan_on_crossing) {
    predict_after_crossing(i, axis, direction);
  } else {
    predict(i);
  }
  look_ahead_.on_predicted();
  look_ahead_.on_event_end();
}

template <MotionPolicy Motion>
double Engine<Motion>::set_crossing(std::int32_t i, int cx, int cy) {
  Record& a = hot_[static_cast<std::size_t>(i)];
  if constexpr (!Motion::accelerated) {
    const CellCrossing first =
        ballistic_first_exit(a.x, a.y, a.vx, a.vy, grid_.lower(cx), grid_.lower(cx + 1),
                             grid_.lower(cy), grid_.lower(cy + 1));
    a.cell.set_exit(first.axis, first.direction);
    return now_ + first.time;
  }
  const AxisExit ex =
      Motion::cell_exit(a.x, a.vx, Motion::ax(a), grid_.lower(cx), grid_.lower(cx + 1));
  const AxisExit ey =
      Motion::cell_exit(a.y, a.vy, Motion::ay(a), grid_.lower(cy), grid_.lower(cy + 1));
  const bool x_first = ex.time <= ey.time;  // a coin flip: select, do not branch
  a.cell.set_exit(x_first ? 0 : 1, x_first ? ex.direction : ey.direction);
  return now_ + branchless_select(x_first, ex.time, ey.time);
}

template <MotionPolicy Motion>
[[gnu::always_inline]] inline void Engine<Motion>::scan_cell(std::int32_t i, int column, int row,
                                                             double shift_x, double shift_y,
                                                             double& best, std::int32_t& partner,
                                                             double horizon) const {
  const Particle& a = hot_[static_cast<std::size_t>(i)];
  const double ax = a.x - shift_x;
  const double ay = a.y - shift_y;
  const int cell = row * grid_.cells_per_side() + column;
  const int n = grid_.count(cell);
  const std::int32_t* members = grid_.members(cell);
  double local_best = best;
  std::int32_t local_partner = partner;
  for (int k = 0; k < n; ++k) {
    const std::int32_t j = members[k];
    if (j == i) continue;
    const Particle& b = hot_[static_cast<std::size_t>(j)];
    const double dx = Motion::x_at(b, now_) - ax;
    const double dy = Motion::y_at(b, now_) - ay;
    const double dvx = Motion::vx_at(b, now_) - a.vx;
    const double dvy = Motion::vy_at(b, now_) - a.vy;
    const double t =
        Motion::contact_time(dx, dy, dvx, dvy, Motion::ax(b) - Motion::ax(a),
                             Motion::ay(b) - Motion::ay(a), 1.0, std::min(horizon, local_best));
    if (t < local_best) {
      local_best = t;
      local_partner = j;
    }
  }
  best = local_best;
  partner = local_partner;
}

template <MotionPolicy Motion>
void Engine<Motion>::scan_batch(std::int32_t i, const ScanCell* cells, int count, double& best,
                                std::int32_t& partner) const {
  // Straight flights, cells of capacity 4. Written for the branch predictor, which the plain
  // loop of scan_cell keeps missing: all four member slots of every cell are copied and the
  // count advanced, so there is one loop over the candidates instead of a short loop of
  // unpredictable length per cell; a branch-free first pass keeps the pairs that approach
  // and meet (particle i itself does not: its relative velocity is zero), and only those pay
  // for the root. Same root and candidate order as scan_cell.
  constexpr int capacity = 4;
  std::int32_t index[9 * capacity];
  std::uint8_t image[9 * capacity];
  int n = 0;
  for (int c = 0; c < count; ++c) {
    const std::int32_t* members = grid_.members(cells[c].cell);
    for (int k = 0; k < capacity; ++k) {
      index[n + k] = members[k];
      image[n + k] = static_cast<std::uint8_t>(c);
    }
    n += grid_.count(cells[c].cell);
  }
  // Pass 1, cheap and branch-free: which candidates approach and meet (about one in four);
  // their numbers are packed to the front. Pass 2 takes the square root and the division
  // for those alone.
  const Particle& a = hot_[static_cast<std::size_t>(i)];
  double gap[9 * capacity], approach[9 * capacity], discriminant[9 * capacity];
  int hits = 0;
  for (int k = 0; k < n; ++k) {
    const std::int32_t j = index[k];
    const Particle& b = hot_[static_cast<std::size_t>(j)];
    const ScanCell& cell = cells[image[k]];
    const double dx = Motion::x_at(b, now_) - cell.x;
    const double dy = Motion::y_at(b, now_) - cell.y;
    const double dvx = b.vx - a.vx;
    const double dvy = b.vy - a.vy;
    const double u = dx * dvx + dy * dvy;
    const double c = dx * dx + dy * dy - 1.0;  // sigma = 1
    const double d = u * u - (dvx * dvx + dvy * dvy) * c;
    index[hits] = j;
    gap[hits] = c;
    approach[hits] = u;
    discriminant[hits] = d;
    hits += static_cast<int>(u < 0.0) & static_cast<int>(d > 0.0);
  }
  double local_best = best;
  std::int32_t local_partner = partner;
  for (int k = 0; k < hits; ++k) {
    const double root = gap[k] / (-approach[k] + std::sqrt(discriminant[k]));
    const double t = root > 0.0 ? root : 0.0;
    local_partner = t < local_best ? index[k] : local_partner;
    local_best = t < local_best ? t : local_best;
  }
  best = local_best;
  partner = local_partner;
}

template <MotionPolicy Motion>
void Engine<Motion>::predict(std::int32_t i) {
  Record& a = hot_[static_cast<std::size_t>(i)];
  Motion::advance(a, now_);
  const int cx = a.cell.column();
  const int cy = a.cell.row();
  const double t_crossing = set_crossing(i, cx, cy);
  const double horizon = Motion::partial_rescan_on_crossing ? infinite_time : t_crossing - now_;
  double best = infinite_time;
  std::int32_t partner = -1;
  if (batched_scan()) {
    const int m = grid_.cells_per_side();
    ScanCell cells[9];
    for (int ky = 0; ky < 3; ++ky) {
      for (int kx = 0; kx < 3; ++kx) {
        cells[3 * ky + kx] = {grid_.neighbour(cy, ky) * m + grid_.neighbour(cx, kx),
                              a.x - grid_.shift(cx, kx), a.y - grid_.shift(cy, ky)};
      }
    }
    scan_batch(i, cells, 9, best, partner);
  } else {
    for (int ky = 0; ky < 3; ++ky) {
      const int row = grid_.neighbour(cy, ky);
      const double sy = grid_.shift(cy, ky);
      for (int kx = 0; kx < 3; ++kx) {
        scan_cell(i, grid_.neighbour(cx, kx), row, grid_.shift(cx, kx), sy, best, partner, horizon);
      }
    }
  }
  a.partner = partner;
  a.partner_counter = partner >= 0 ? hot_[static_cast<std::size_t>(partner)].counter : 0U;
  a.t_collision = now_ + best;
  schedule(i, t_crossing);
}

template <MotionPolicy Motion>
void Engine<Motion>::predict_after_crossing(std::int32_t i, int axis, int direction) {
  Record& a = hot_[static_cast<std::size_t>(i)];
  const int cx = a.cell.column();
  const int cy = a.cell.row();
  const double t_crossing = set_crossing(i, cx, cy);
  const int k_new = direction > 0 ? 2 : 0;  // the newly adjacent column or row
  double best = a.t_collision - now_;
  std::int32_t partner = -1;
  if (batched_scan()) {
    const int m = grid_.cells_per_side();
    ScanCell cells[3];
    for (int k = 0; k < 3; ++k) {
      const int kx = axis == 0 ? k_new : k;
      const int ky = axis == 0 ? k : k_new;
      cells[k] = {grid_.neighbour(cy, ky) * m + grid_.neighbour(cx, kx), a.x - grid_.shift(cx, kx),
                  a.y - grid_.shift(cy, ky)};
    }
    scan_batch(i, cells, 3, best, partner);
  } else if (axis == 0) {
    const int column = grid_.neighbour(cx, k_new);
    const double sx = grid_.shift(cx, k_new);
    for (int ky = 0; ky < 3; ++ky) {
      scan_cell(i, column, grid_.neighbour(cy, ky), sx, grid_.shift(cy, ky), best, partner,
                infinite_time);
    }
  } else {
    const int row = grid_.neighbour(cy, k_new);
    const double sy = grid_.shift(cy, k_new);
    for (int kx = 0; kx < 3; ++kx) {
      scan_cell(i, grid_.neighbour(cx, kx), row, grid_.shift(cx, kx), sy, best, partner,
                infinite_time);
    }
  }
  if (partner >= 0) {
    a.partner = partner;
    a.partner_counter = hot_[static_cast<std::size_t>(partner)].counter;
    a.t_collision = now_ + best;
  }
  schedule(i, t_crossing);
}

template <MotionPolicy Motion>
void Engine<Motion>::schedule(std::int32_t i, double t_crossing) {
  const Record& a = hot_[static_cast<std::size_t>(i)];
  calendar_.update(static_cast<std::size_t>(i), std::min(a.t_collision, t_crossing));
}

template <MotionPolicy Motion>
void Engine<Motion>::mark_changed(std::int32_t i) {
  if (in_start_) return;  // start_forcing() rebuilds everything afterwards
  if (std::find(changed_.begin(), changed_.end(), i) == changed_.end()) changed_.push_back(i);
}

template <MotionPolicy Motion>
void Engine<Motion>::repredict_changed(std::int32_t i, std::int32_t j) {
  for (const std::int32_t k : changed_) {
    if (k != i && k != j) predict(k);
  }
  changed_.clear();
}

template <MotionPolicy Motion>
Eigen::Vector2d Engine<Motion>::velocity(std::size_t i) {
  Particle& p = hot_[forcing_index(i)];
  Motion::advance(p, now_);
  return {p.vx, p.vy};
}

template <MotionPolicy Motion>
void Engine<Motion>::set_velocity(std::size_t i, const Eigen::Vector2d& v) {
  Particle& p = hot_[forcing_index(i)];
  Motion::advance(p, now_);
  roll_aggregates(now_);
  const double dvx = v.x() - p.vx;
  const double dvy = v.y() - p.vy;
  kinetic_ += 0.5 * (v.squaredNorm() - (p.vx * p.vx + p.vy * p.vy));
  momentum_ += Eigen::Vector2d{dvx, dvy};
  if constexpr (Motion::accelerated) kinetic_rate_ += p.ax * dvx + p.ay * dvy;
  p.vx = v.x();
  p.vy = v.y();
  ++p.counter;
  mark_changed(static_cast<std::int32_t>(i));
}

template <MotionPolicy Motion>
Eigen::Vector2d Engine<Motion>::acceleration(std::size_t i) const {
  const Particle& p = hot_[forcing_index(i)];
  return {Motion::ax(p), Motion::ay(p)};
}

template <MotionPolicy Motion>
void Engine<Motion>::set_acceleration(std::size_t i, const Eigen::Vector2d& acc) {
  if constexpr (!Motion::accelerated) {
    (void)i;
    (void)acc;
    throw SimulationError(
        "the forcing set an acceleration, but the engine runs ballistic motion (the forcing "
        "must report uses_acceleration())");
  } else {
    Particle& p = hot_[forcing_index(i)];
    Motion::advance(p, now_);
    roll_aggregates(now_);
    kinetic_rate_ += (acc.x() - p.ax) * p.vx + (acc.y() - p.ay) * p.vy;
    kinetic_curvature_ += acc.squaredNorm() - (p.ax * p.ax + p.ay * p.ay);
    force_ += Eigen::Vector2d{acc.x() - p.ax, acc.y() - p.ay};
    p.ax = acc.x();
    p.ay = acc.y();
    ++p.counter;
    mark_changed(static_cast<std::int32_t>(i));
  }
}

template <MotionPolicy Motion>
void Engine<Motion>::roll_aggregates(double t) {
  const double tau = t - aggregate_time_;
  const double inverse_2n = 0.5 / static_cast<double>(hot_.size());
  if constexpr (!Motion::accelerated) {
    tally_.thermal_energy_integral += (kinetic_ - momentum_.squaredNorm() * inverse_2n) * tau;
  } else {
    const double tau2 = tau * tau;
    const double tau3 = tau2 * tau;
    const double kinetic_integral =
        kinetic_ * tau + kinetic_rate_ * tau2 / 2.0 + kinetic_curvature_ * tau3 / 6.0;
    const double momentum2_integral = momentum_.squaredNorm() * tau + momentum_.dot(force_) * tau2 +
                                      force_.squaredNorm() * tau3 / 3.0;
    tally_.thermal_energy_integral += kinetic_integral - momentum2_integral * inverse_2n;
    const double work = kinetic_rate_ * tau + kinetic_curvature_ * tau2 / 2.0;
    tally_.energy_injected += work;
    kinetic_ += work;
    kinetic_rate_ += kinetic_curvature_ * tau;
    momentum_ += force_ * tau;
  }
  aggregate_time_ = t;
}

template <MotionPolicy Motion>
void Engine<Motion>::recompute_aggregates() {
  kinetic_ = 0.0;
  kinetic_rate_ = 0.0;
  kinetic_curvature_ = 0.0;
  momentum_.setZero();
  force_.setZero();
  for (const Particle& p : hot_) {
    kinetic_ += 0.5 * (p.vx * p.vx + p.vy * p.vy);
    momentum_ += Eigen::Vector2d{p.vx, p.vy};
    if constexpr (Motion::accelerated) {
      kinetic_rate_ += p.ax * p.vx + p.ay * p.vy;
      kinetic_curvature_ += p.ax * p.ax + p.ay * p.ay;
      force_ += Eigen::Vector2d{p.ax, p.ay};
    }
  }
  aggregate_time_ = now_;
}

/// Brings one coordinate that has left [0, box) by less than a box back in, counting the
/// crossing in its image.
inline void wrap_into_box(double& x, int& image, double box) {
  if (x < 0.0) {
    x += box;
    --image;
  }
  if (x >= box) {
    x -= box;
    ++image;
  }
}

template <MotionPolicy Motion>
void Engine<Motion>::synchronise(double t) {
  now_ = t;
  roll_aggregates(t);
  tally_.duration += t;
  const double box = grid_.box();
  for (std::size_t i = 0; i < hot_.size(); ++i) {
    Particle& p = hot_[i];
    Motion::advance(p, t);
    wrap_into_box(p.x, image_[i].x(), box);
    wrap_into_box(p.y, image_[i].y(), box);
    p.t = 0.0;
  }
  now_ = 0.0;
  rebuild();
  ++stats_.synchronisations;
  if (check_overlaps_) check_overlaps();
}

template <MotionPolicy Motion>
void Engine<Motion>::rebuild() {
  // Re-number the particles internally in cell order (row-major cells, then particle id), so
  // neighbours are close in memory and in the calendar. A pure function of the state.
  const std::size_t n = hot_.size();
  const int m = grid_.cells_per_side();
  const auto cells = static_cast<std::size_t>(m) * static_cast<std::size_t>(m);
  std::vector<std::size_t> start(cells + 1, 0);
  std::vector<std::int32_t> cell_of(n);
  for (std::size_t id = 0; id < n; ++id) {
    const Particle& p = hot_[static_cast<std::size_t>(slot_[id])];
    const int cx = grid_.column_of(p.x);
    const int cy = grid_.column_of(p.y);
    cell_of[id] = cy * m + cx;
    ++start[static_cast<std::size_t>(cell_of[id]) + 1];
  }
  for (std::size_t c = 0; c < cells; ++c) start[c + 1] += start[c];
  std::vector<Record> hot(n);
  std::vector<Eigen::Vector2i> image(n);
  grid_.clear();
  for (std::size_t id = 0; id < n; ++id) {
    const auto cell = static_cast<std::size_t>(cell_of[id]);
    const std::size_t k = start[cell]++;
    const auto old = static_cast<std::size_t>(slot_[id]);
    hot[k] = hot_[old];
    image[k] = image_[old];
    const int cx = static_cast<int>(cell % static_cast<std::size_t>(m));
    const int cy = static_cast<int>(cell / static_cast<std::size_t>(m));
    hot[k].cell.set_cell(cx, cy);
    hot[k].counter = 0;
    id_[k] = static_cast<std::int32_t>(id);
    slot_[id] = static_cast<std::int32_t>(k);
    grid_.insert(static_cast<int>(cell), static_cast<std::int32_t>(k));
  }
  hot_.swap(hot);
  image_.swap(image);
  calendar_.reset(n);
  for (std::size_t i = 0; i < n; ++i) predict(static_cast<std::int32_t>(i));
  recompute_aggregates();
}

template <MotionPolicy Motion>
void Engine<Motion>::check_overlaps() const {
  // All clocks are equal after a synchronisation; compare positions directly.
  constexpr double tolerance = 1e-9;
  const double limit2 = (1.0 - tolerance) * (1.0 - tolerance);
  const int m = grid_.cells_per_side();
  for (std::size_t i = 0; i < hot_.size(); ++i) {
    const Particle& a = hot_[i];
    const int cx = a.cell.column();
    const int cy = a.cell.row();
    for (int ky = 0; ky < 3; ++ky) {
      for (int kx = 0; kx < 3; ++kx) {
        const int cell = grid_.neighbour(cy, ky) * m + grid_.neighbour(cx, kx);
        const std::int32_t* members = grid_.members(cell);
        for (int k = 0; k < grid_.count(cell); ++k) {
          const auto j = static_cast<std::size_t>(members[k]);
          if (j <= i) continue;
          const Particle& b = hot_[j];
          const double dx = Motion::x_at(b, a.t) + grid_.shift(cx, kx) - Motion::x_at(a, a.t);
          const double dy = Motion::y_at(b, a.t) + grid_.shift(cy, ky) - Motion::y_at(a, a.t);
          const double r2 = dx * dx + dy * dy;
          if (r2 < limit2) {
            std::ostringstream message;
            message.precision(17);
            message << "overlap: particles " << id_[i] << " and " << id_[j] << " are at distance "
                    << std::sqrt(r2) << " sigma (< sigma = 1) after " << stats_.collisions
                    << " collisions";
            throw SimulationError(message.str());
          }
        }
      }
    }
  }
}

template <MotionPolicy Motion>
Eigen::Vector2d Engine<Motion>::position(std::size_t i) const {
  const Particle& p = hot_[internal(i)];
  return {p.x, p.y};
}

template <MotionPolicy Motion>
Eigen::Vector2d Engine<Motion>::velocity_of(std::size_t i) const {
  const Particle& p = hot_[internal(i)];
  return {p.vx, p.vy};
}

template <MotionPolicy Motion>
Eigen::Vector2d Engine<Motion>::acceleration_of(std::size_t i) const {
  const Particle& p = hot_[internal(i)];
  return {Motion::ax(p), Motion::ay(p)};
}

template <MotionPolicy Motion>
void Engine<Motion>::fill_frame(formats::Frame& frame) const {
  const std::size_t n = hot_.size();
  frame.box = Eigen::Vector2d{grid_.box(), grid_.box()};
  frame.position.resize(n);
  frame.velocity.resize(n);
  frame.image.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    const auto k = static_cast<std::size_t>(slot_[i]);
    frame.position[i] = {hot_[k].x, hot_[k].y};
    frame.velocity[i] = {hot_[k].vx, hot_[k].vy};
    frame.image[i] = image_[k];
  }
}

template <MotionPolicy Motion>
std::vector<formats::CollisionRecord> Engine<Motion>::take_collision_log() {
  std::vector<formats::CollisionRecord> out;
  out.swap(log_);
  return out;
}

template <MotionPolicy Motion>
std::size_t Engine<Motion>::memory_bytes() const {
  return hot_.capacity() * sizeof(Record) + image_.capacity() * sizeof(Eigen::Vector2i) +
         (id_.capacity() + slot_.capacity()) * 4 + calendar_.memory_bytes() + grid_.memory_bytes();
}

}  // namespace gran::sim
