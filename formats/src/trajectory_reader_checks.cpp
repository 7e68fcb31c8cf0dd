// TrajectoryReader, part 3: the physics data-schema promises, checked at open and for every
// frame read, so that every analysis refuses what `gran-analyze validate` refuses.
//
// At open, for gran's own files: the observables finite, and for files gran-sim wrote T > 0,
// kinetic energy and interval collision counts >= 0, interval durations > 0 after the first
// frame; the stored particles and box equal to the file's; the frame checksums (schema 1.3)
// of step, time, box edges and observables. Per collision row read: finite values, two
// distinct indices below N, restitution in [0, 1], non-negative speeds and impulse, times in
// order, and (schema 1.3) each frame's rows against their checksum.
//
// At open: positive finite masses and diameters; a box large enough for N disks (packing
// fraction at most that of the hexagonal close packing); increasing steps (strictly for
// gran-sim files); the stored frame_interval positive and packing_fraction equal to
// N pi d^2 / (4 Lx Ly). Per frame: finite
// velocities whose kinetic energy is finite; for gran's own files, positions inside [0, L) up
// to rounding; for files gran-sim wrote, no two disks overlapping by more than the tolerance
// below (other writers of gran's layout, such as test fixtures, may place disks freely).

#include <zlib.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "gran/formats/observables.hpp"
#include "gran/formats/parameter_keys.hpp"
#include "layout.hpp"
#include "parameters_io.hpp"
#include "trajectory_reader_impl.hpp"

namespace gran::formats {

using detail::Handle;
using detail::ObjectKind;
using namespace reader_detail;

namespace {
// Hexagonal close packing, the densest packing of equal disks.
constexpr double max_packing = std::numbers::pi / (2.0 * std::numbers::sqrt3);
// Relative tolerances: event times and wrapped positions carry rounding errors of a few ulps
// of L and sigma; 1e-9 (positions) and 1e-6 (overlaps) leave orders of magnitude of margin
// and still catch every real violation (an overlap of a millionth of a diameter is unphysical
// for hard disks).
constexpr double position_tolerance = 1e-9;
constexpr double overlap_tolerance = 1e-6;
// |v| above this makes m v^2 overflow: no kinetic energy, temperature or pressure exists.
constexpr double max_speed = 1e150;
}  // namespace

bool TrajectoryReader::Impl::simulated() const {
  return info.creator.rfind("gran-sim", 0) == 0;
}

void TrajectoryReader::Impl::check_physics_at_open() {
  const hid_t f = file.get();
  const std::size_t n = info.particle_count;
  for (const char* name : {"mass", "diameter", "radius"}) {
    const std::string path = group + "/" + name;
    if (detail::kind_of(f, path) != ObjectKind::dataset) continue;
    Handle d = detail::open_dataset(f, path);
    const std::vector<double> values = detail::read_doubles(d.get());
    for (std::size_t i = 0; i < values.size(); ++i) {
      if (!(values[i] > 0.0) || !std::isfinite(values[i])) {
        fail(path, "expected positive finite values, found " + real(values[i]) + " for particle " +
                       num(i));
      }
    }
  }
  const double disk_area =
      static_cast<double>(n) * std::numbers::pi * info.diameter * info.diameter / 4.0;
  for (std::size_t k = 0; k < boxes.size(); ++k) {
    const double area = boxes[k].x() * boxes[k].y();
    if (!(disk_area <= max_packing * area * (1.0 + position_tolerance))) {
      fail(group + "/box/edges", "expected a box that holds " + num(n) + " disks of diameter " +
                                     real(info.diameter) + " (packing fraction at most " +
                                     real(max_packing) + "), found edges (" + real(boxes[k].x()) +
                                     ", " + real(boxes[k].y()) + ") at frame " + num(k) +
                                     ", packing fraction " + real(disk_area / area));
    }
  }
  // gran-sim numbers its frames 0, 1, 2, ...; other writers may repeat a step (never go back).
  const bool by_simulation = simulated();
  for (std::size_t k = 1; k < steps.size(); ++k) {
    if (steps[k] < steps[k - 1] || (by_simulation && steps[k] == steps[k - 1])) {
      fail(group + "/position/step",
           std::string(by_simulation ? "expected strictly increasing" : "expected non-decreasing") +
               " steps, found " + std::to_string(steps[k]) + " at frame " + num(k) + " after " +
               std::to_string(steps[k - 1]));
    }
  }
  if (detail::kind_of(f, str(layout::parameters)) != ObjectKind::group) return;
  Handle parameters_group = detail::open_group(f, str(layout::parameters));
  const Parameters stored = detail::read_parameters(parameters_group.get());
  const auto number = [&](std::string_view key) -> std::optional<double> {
    const auto it = stored.find(str(key));
    if (it == stored.end()) return std::nullopt;
    if (const double* v = std::get_if<double>(&it->second)) return *v;
    if (const std::int64_t* v = std::get_if<std::int64_t>(&it->second)) {
      return static_cast<double>(*v);
    }
    return std::nullopt;
  };
  const std::string where = str(layout::parameters) + "/";
  if (const auto dt = number(parameter_keys::frame_interval)) {
    if (!(*dt > 0.0) || !std::isfinite(*dt)) {
      fail(where + str(parameter_keys::frame_interval),
           "expected a positive finite frame interval, found " + real(*dt));
    }
  }
  if (const auto stored_n = number(parameter_keys::particles)) {
    if (*stored_n != static_cast<double>(n)) {
      fail(where + str(parameter_keys::particles), "expected the particle count of " + group +
                                                       " (" + num(n) + "), found " +
                                                       real(*stored_n));
    }
  }
  if (const auto length = number(parameter_keys::box); length && !boxes.empty()) {
    const Eigen::Vector2d& first = boxes.front();
    const auto same = [&](double edge) { return std::abs(*length - edge) <= 1e-9 * edge; };
    // gran-sim's box is square and constant; other writers of the layout may store another L.
    if (!(*length > 0.0) || !std::isfinite(*length) ||
        (by_simulation && (!same(first.x()) || !same(first.y())))) {
      fail(where + str(parameter_keys::box),
           std::string(by_simulation ? "expected the box edge of frame 0 (" + real(first.x()) +
                                           ", " + real(first.y()) + ")"
                                     : "expected a positive finite box edge") +
               ", found " + real(*length));
    }
  }
  if (const auto nu = number(parameter_keys::packing_fraction); nu && !boxes.empty()) {
    const double actual = disk_area / (boxes.front().x() * boxes.front().y());
    if (!(std::abs(*nu - actual) <= 1e-6 * actual)) {
      fail(where + str(parameter_keys::packing_fraction),
           "expected N pi d^2 / (4 Lx Ly) = " + real(actual) + " (N = " + num(n) + ", box (" +
               real(boxes.front().x()) + ", " + real(boxes.front().y()) + ")), found " + real(*nu));
    }
  }
}

void TrajectoryReader::Impl::check_frame(const Frame& frame, std::size_t index) const {
  const std::size_t n = frame.position.size();
  for (std::size_t i = 0; i < frame.velocity.size(); ++i) {
    if (!(frame.velocity[i].cwiseAbs().maxCoeff() <= max_speed)) {
      fail(velocity.path + "/value",
           "expected speeds below " + real(max_speed) + " (a finite kinetic energy), found (" +
               real(frame.velocity[i].x()) + ", " + real(frame.velocity[i].y()) +
               ") for particle " + num(i) + " at frame " + num(index));
    }
  }
  if (!own_file) return;
  const Eigen::Vector2d box = frame.box;
  for (std::size_t i = 0; i < n; ++i) {
    for (int a = 0; a < 2; ++a) {
      const double x = frame.position[i][a];
      if (!(x >= -position_tolerance * box[a] && x <= box[a] * (1.0 + position_tolerance))) {
        fail(position.path + "/value", "expected positions inside the box [0, " + real(box[a]) +
                                           "), found (" + real(frame.position[i].x()) + ", " +
                                           real(frame.position[i].y()) + ") for particle " +
                                           num(i) + " at frame " + num(index));
      }
    }
  }
  if (!simulated()) return;
  // Overlaps: a cell grid with cells at least one diameter wide, each disk compared with the
  // disks of its own and the 8 neighbouring cells (every pair once for grids of 3 x 3 or more;
  // smaller grids compare all pairs).
  const double d = info.diameter;
  const double limit = d * d * (1.0 - overlap_tolerance) * (1.0 - overlap_tolerance);
  // At most about sqrt(N) cells a side: cells wider than a diameter find the same pairs, and a
  // damaged box or diameter then cannot ask for more cells than there are disks.
  const double max_cells = std::max(1.0, std::floor(std::sqrt(static_cast<double>(n))));
  const auto cells_along = [&](double length) {
    return static_cast<std::size_t>(std::clamp(std::floor(length / d), 1.0, max_cells));
  };
  const std::size_t cx = cells_along(box.x()), cy = cells_along(box.y());
  const auto overlap = [&](std::size_t i, std::size_t j) {
    Eigen::Vector2d r = frame.position[i] - frame.position[j];
    for (int a = 0; a < 2; ++a) r[a] -= box[a] * std::round(r[a] / box[a]);
    if (r.squaredNorm() < limit) {
      fail(position.path + "/value",
           "expected no overlapping disks (distance >= " + real(d) + " up to " +
               real(overlap_tolerance) + " relative), found particles " + num(i) + " and " +
               num(j) + " at distance " + real(r.norm()) + " at frame " + num(index));
    }
  };
  if (cx < 3 || cy < 3 || n < 2) {
    for (std::size_t i = 0; i < n; ++i) {
      for (std::size_t j = i + 1; j < n; ++j) overlap(i, j);
    }
    return;
  }
  const auto cell_of = [&](const Eigen::Vector2d& p) {
    const auto c = [](double x, double length, std::size_t cells) {
      const auto k =
          static_cast<std::size_t>(std::max(0.0, x / length * static_cast<double>(cells)));
      return std::min(k, cells - 1);
    };
    return c(p.x(), box.x(), cx) + cx * c(p.y(), box.y(), cy);
  };
  std::vector<std::size_t> start(cx * cy + 1, 0), order(n);
  std::vector<std::size_t> cell(n);
  for (std::size_t i = 0; i < n; ++i) ++start[(cell[i] = cell_of(frame.position[i])) + 1];
  for (std::size_t c = 0; c < cx * cy; ++c) start[c + 1] += start[c];
  std::vector<std::size_t> fill(start.begin(), start.end() - 1);
  for (std::size_t i = 0; i < n; ++i) order[fill[cell[i]]++] = i;
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t x = cell[i] % cx, y = cell[i] / cx;
    for (std::size_t dy = 0; dy < 3; ++dy) {
      for (std::size_t dx = 0; dx < 3; ++dx) {
        const std::size_t c = (x + cx + dx - 1) % cx + cx * ((y + cy + dy - 1) % cy);
        for (std::size_t k = start[c]; k < start[c + 1]; ++k) {
          if (order[k] > i) overlap(i, order[k]);
        }
      }
    }
  }
}

void TrajectoryReader::Impl::read_checksums(std::size_t frames) {
  checksums.clear();
  const std::string path = str(layout::frame_checksums);
  if (frames == 0 || detail::kind_of(file.get(), path) != ObjectKind::dataset) return;
  Handle d = detail::open_dataset(file.get(), path);
  checksums.resize(frames * layout::checksum_columns);
  detail::read_rows(d.get(), H5T_NATIVE_UINT64, 0, frames, checksums.data());
  for (std::size_t k = 0; k < frames; ++k) {
    const std::uint64_t* row = checksums.data() + layout::checksum_columns * k;
    const std::uint64_t previous_rows = k == 0 ? 0 : collision_rows_until(k - 1);
    if (row[0] > 0xffffffffU || row[1] > 0xffffffffU || row[3] > 0xffffffffU ||
        row[2] < previous_rows) {
      fail(path, "expected CRC-32 values and a non-decreasing collision row count, found (" +
                     std::to_string(row[0]) + ", " + std::to_string(row[1]) + ", " +
                     std::to_string(row[2]) + ", " + std::to_string(row[3]) + ") at frame " +
                     num(k));
    }
  }
}

void TrajectoryReader::Impl::check_observables() {
  const hid_t f = file.get();
  const std::size_t frames = info.frame_count;
  std::vector<std::vector<double>> series;
  if (detail::kind_of(f, str(layout::observables)) == ObjectKind::group) {
    Handle obs = detail::open_group(f, str(layout::observables));
    for (const std::string& name : detail::children(obs.get())) {
      const std::string path = str(layout::observables) + "/" + name + "/value";
      if (detail::kind_of(obs.get(), name + "/value") != ObjectKind::dataset) continue;
      Handle value = detail::open_dataset(obs.get(), name + "/value");
      const std::vector<hsize_t> shape = detail::shape_of(value.get());
      const H5T_class_t type = detail::type_class_of(value.get());
      if (shape.size() != 1 || shape[0] < frames || (type != H5T_FLOAT && type != H5T_INTEGER)) {
        fail(path, "expected " + num(frames) + " numbers (one per frame), found " +
                       detail::describe_type(value.get()) + " " + detail::describe_shape(shape));
      }
      std::vector<double>& v = series.emplace_back(frames);
      detail::read_rows(value.get(), H5T_NATIVE_DOUBLE, 0, frames, v.data());
      // What data-schema promises of gran-sim's series (data-schema/trajectory.tsv).
      const bool by_simulation = simulated();
      for (std::size_t k = 0; k < frames; ++k) {
        const double x = v[k];
        const char* expected = nullptr;
        if (!std::isfinite(x)) {
          expected = "a finite value";
        } else if (!by_simulation) {
          continue;
        } else if (name == observables::temperature.name && !(x > 0.0)) {
          expected = "a positive temperature";
        } else if ((name == observables::kinetic_energy.name ||
                    name == observables::interval_collisions.name) &&
                   !(x >= 0.0)) {
          expected = "a value >= 0";
        } else if (name == observables::interval_duration.name && !(x > 0.0) &&
                   !(k == 0 && x == 0.0)) {
          expected = "a positive interval length (0 only at frame 0)";
        }
        if (expected) {
          fail(path,
               std::string("expected ") + expected + ", found " + real(x) + " at frame " + num(k));
        }
      }
    }
  }
  if (!checksummed()) return;
  // data-schema/on-disk.md, "Checksums": step, time, box edges, then the observables in order.
  std::vector<double> row(series.size());
  for (std::size_t k = 0; k < frames; ++k) {
    const Eigen::Vector2d& box = edges_time_dependent ? boxes[k] : boxes.front();
    const double edges[2] = {box.x(), box.y()};
    for (std::size_t s = 0; s < series.size(); ++s) row[s] = series[s][k];
    uLong crc = crc32_z(0, Z_NULL, 0);
    crc = crc32_z(crc, reinterpret_cast<const Bytef*>(&steps[k]), sizeof steps[k]);
    crc = crc32_z(crc, reinterpret_cast<const Bytef*>(&times[k]), sizeof times[k]);
    crc = crc32_z(crc, reinterpret_cast<const Bytef*>(edges), sizeof edges);
    crc = crc32_z(crc, reinterpret_cast<const Bytef*>(row.data()), row.size() * sizeof(double));
    if (crc != checksums[layout::checksum_columns * k]) {
      fail(str(layout::frame_checksums),
           "expected the step, time, box edges and observables of frame " + num(k) +
               " to match their checksum, found them changed (damaged data)");
    }
  }
}

void TrajectoryReader::Impl::check_collision(const CollisionRecord& r, std::uint64_t row) const {
  const std::string table = str(layout::collisions) + "/";
  const std::string at = " at row " + std::to_string(row);
  if (!std::isfinite(r.time)) {
    fail(table + str(layout::collision_time), "expected a finite time, found " + real(r.time) + at);
  }
  const auto n = static_cast<std::int64_t>(info.particle_count);
  if (r.i < 0 || r.j < 0 || r.i >= n || r.j >= n || r.i == r.j) {
    fail(table + str(layout::collision_pair),
         "expected two distinct indices in [0, " + std::to_string(n) + "), found (" +
             std::to_string(r.i) + ", " + std::to_string(r.j) + ")" + at);
  }
  if (!(r.restitution >= 0.0 && r.restitution <= 1.0)) {
    fail(table + str(layout::collision_restitution),
         "expected a value in [0, 1], found " + real(r.restitution) + at);
  }
  for (const auto& [name, value] : {std::pair{layout::collision_approach_speed, r.approach_speed},
                                    std::pair{layout::collision_relative_speed, r.relative_speed},
                                    std::pair{layout::collision_impulse, r.impulse}}) {
    if (!std::isfinite(value) || value < 0.0) {
      fail(table + str(name), "expected a finite value >= 0, found " + real(value) + at);
    }
  }
}

}  // namespace gran::formats
