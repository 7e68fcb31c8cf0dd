// TrajectoryReader: gran's own files and foreign H5MD (LAMMPS dump h5md, MDAnalysis H5MDWriter).
//
// Accepted (data-schema/README.md, "Reading other H5MD files"): H5MD 1.0 or 1.1; fixed- or
// variable-length strings; any particles group name (the first one with box dimension 2, else
// the first readable one with dimension 3; gran's own 3D view /particles/trajectory is skipped
// when the primary group is present); dimension 3 with constant z (z dropped, with a warning);
// edges as a D-vector or a diagonal DxD matrix, fixed or time-dependent; shared or per-element
// step/time (each element sampled at the position times); explicit or fixed-interval (scalar)
// step/time; float32 or float64 data and time.

#include "gran/formats/trajectory_reader.hpp"

#include <zlib.h>

#include <algorithm>
#include <cmath>
#include <sstream>

#include "gran/formats/observables.hpp"
#include "gran/formats/parameter_keys.hpp"
#include "layout.hpp"
#include "parameters_io.hpp"
#include "trajectory_reader_impl.hpp"

namespace gran::formats {

using detail::Handle;
using detail::ObjectKind;
using namespace reader_detail;

TrajectoryReader::TrajectoryReader(const std::filesystem::path& path)
    : impl_(std::make_unique<Impl>()) {
  Impl& r = *impl_;
  r.file_name = path.string();
  r.info.path = path;
  r.file = detail::open_file(path, false);
  r.open_h5md();
  r.choose_particles_group();
  r.info.particles_group = r.group;
  const hid_t f = r.file.get();

  r.position = r.open_element("position", true, H5T_FLOAT);
  const std::size_t n = static_cast<std::size_t>(r.position.shape[1]);
  if (n == 0) r.fail(r.position.path + "/value", "expected at least one particle, found N = 0");
  r.info.particle_count = n;
  r.velocity = r.open_element("velocity", r.own_file, H5T_FLOAT);
  r.image = r.open_element("image", r.own_file, H5T_INTEGER);
  for (const Element* e : {&r.velocity, &r.image}) {
    if (e->value && e->shape[1] != n) {
      r.fail(e->path + "/value", "expected N = " + num(n) + " particles (as in " + r.position.path +
                                     "/value), found " + num(e->shape[1]));
    }
  }
  r.info.has_velocity = r.velocity.value.valid();
  // Counters marked unknown (data-schema/README.md) are read for the checksum only.
  r.info.has_image =
      r.image.value.valid() && !detail::has_attribute(r.image.value.get(), "gran_unknown");

  bool float32_time = false;
  r.read_sampling(r.position, r.times, r.steps, float32_time);
  hsize_t frames = std::min<hsize_t>({r.position.shape[0], r.times.size(), r.steps.size()});
  for (const Element* e : {&r.velocity, &r.image}) {
    if (e->value) frames = std::min(frames, e->shape[0]);
  }
  r.open_box(frames);
  // Per-frame series whose last row a killed writer may have left incomplete.
  std::vector<Handle> series;
  if (r.edges_time_dependent)
    series.push_back(detail::open_dataset(f, r.group + "/box/edges/value"));
  if (r.own_file) {
    // Our writer appends every series once per frame: a killed writer leaves the last frame
    // incomplete in some of them, so the complete frames are the shortest series.
    if (detail::kind_of(f, str(layout::observables)) == ObjectKind::group) {
      Handle obs = detail::open_group(f, str(layout::observables));
      for (const std::string& name : detail::children(obs.get())) {
        if (detail::kind_of(obs.get(), name + "/value") != ObjectKind::dataset) continue;
        Handle v = detail::open_dataset(obs.get(), name + "/value");
        const std::vector<hsize_t> shape = detail::shape_of(v.get());
        if (shape.size() != 1) continue;
        frames = std::min(frames, shape[0]);
        series.push_back(std::move(v));
      }
    }
    if (detail::kind_of(f, str(layout::checkpoint_state)) == ObjectKind::dataset) {
      Handle c = detail::open_dataset(f, str(layout::checkpoint_state));
      frames = std::min(frames, detail::shape_of(c.get()).at(0));
      series.push_back(std::move(c));
    }
    const std::string checksums = str(layout::frame_checksums);
    if (detail::kind_of(f, checksums) == ObjectKind::dataset) {
      Handle c = detail::open_dataset(f, checksums);
      const std::vector<hsize_t> shape = detail::shape_of(c.get());
      if (shape.size() != 2 || shape[1] != layout::checksum_columns ||
          detail::type_class_of(c.get()) != H5T_INTEGER || detail::type_size_of(c.get()) != 8) {
        r.fail(checksums, "expected uint64 [F][" + num(layout::checksum_columns) + "], found " +
                              detail::describe_type(c.get()) + " " + detail::describe_shape(shape));
      }
      frames = std::min(frames, shape[0]);
      series.push_back(std::move(c));
    } else {
      std::istringstream version(r.info.schema_version);
      int major = 0, minor = 0;
      char dot = 0;
      version >> major >> dot >> minor;
      if (major > layout::schema_major ||
          (major == layout::schema_major && minor >= layout::checksums_since_minor)) {
        r.fail(checksums, "expected the frame checksums of a schema " + r.info.schema_version +
                              " file, found nothing");
      }
    }
  }
  // A writer killed inside H5Fflush can leave the last frame's metadata on disk but not its
  // data (HDF5: "addr overflow"); such a frame was never completed, so drop it.
  const auto last_row_readable = [&](hsize_t row) {
    for (const Element* e : {&r.position, &r.velocity, &r.image}) {
      if (e->value && !detail::row_is_readable(e->value.get(), row)) return false;
    }
    return std::all_of(series.begin(), series.end(),
                       [&](const Handle& h) { return detail::row_is_readable(h.get(), row); });
  };
  while (frames > 0 && !last_row_readable(frames - 1)) {
    --frames;
    r.info.warnings.push_back(r.group + ": frame " + num(static_cast<std::size_t>(frames)) +
                              " is incomplete (writer killed mid-frame?) and was ignored");
  }
  const auto frame_count = static_cast<std::size_t>(frames);
  r.times.resize(frame_count);
  r.steps.resize(frame_count);
  r.check_times();
  for (const Element* e : {&r.velocity, &r.image}) {
    if (e->value) r.check_same_sampling(*e, frame_count);
  }
  if (r.edges_time_dependent) {
    const std::string edges_path = r.group + "/box/edges";
    Handle edges = detail::open_dataset(f, edges_path + "/value");
    r.check_same_sampling({edges_path, Handle{}, detail::shape_of(edges.get())}, frame_count);
    r.read_box_rows(edges.get(), edges_path + "/value", frame_count);
  }
  r.info.frame_count = frame_count;
  if (frame_count > 0) {
    r.info.first_time = r.times.front();
    r.info.last_time = r.times.back();
  }
  r.read_diameter();
  r.check_physics_at_open();
  if (r.own_file) {
    r.read_checksums(frame_count);
    r.check_observables();
  }

  if (r.info.file_dimension == 3 && frame_count > 0) {
    std::vector<double> xyz(3 * n);
    detail::read_rows(r.position.value.get(), H5T_NATIVE_DOUBLE, 0, 1, xyz.data());
    r.z_value = xyz[2];
    r.check_z(xyz, 0, r.position.path + "/value");
    r.info.warnings.push_back(
        r.group + ": dimension 3 read as quasi-2D (constant z = " + real(r.z_value) + " dropped)");
  }
  if (float32_time) {
    r.info.warnings.push_back(r.group + "/position/time: float32 times (about 7 digits)");
  }
  if (detail::describe_type(r.position.value.get()) == "float32") {
    r.info.warnings.push_back(r.position.path + "/value: float32 data converted to float64");
  }
  if (!r.info.has_velocity) {
    r.info.warnings.push_back(r.group + ": no velocity element (frames carry no velocities)");
  }
  if (detail::kind_of(f, str(layout::collisions)) == ObjectKind::group) {
    const std::string t = str(layout::collisions) + "/";
    std::size_t rows = SIZE_MAX;
    for (const std::string_view c :
         {layout::collision_time, layout::collision_pair, layout::collision_approach_speed,
          layout::collision_relative_speed, layout::collision_restitution,
          layout::collision_impulse}) {
      Handle d = detail::open_dataset(f, t + str(c));
      rows = std::min(rows, static_cast<std::size_t>(detail::shape_of(d.get()).at(0)));
    }
    if (r.checksummed()) {
      // The rows of the complete frames; a killed writer may have left more of the next one.
      const std::uint64_t logged = r.collision_rows_until(frame_count - 1);
      if (logged > rows) {
        r.fail(str(layout::collisions), "expected the " + std::to_string(logged) +
                                            " collision rows that " + str(layout::frame_checksums) +
                                            " counts up to frame " + num(frame_count - 1) +
                                            " in every column, found " + num(rows));
      }
      rows = static_cast<std::size_t>(logged);
    }
    r.info.collision_count = rows;
  }
}

TrajectoryReader::TrajectoryReader(TrajectoryReader&&) noexcept = default;
TrajectoryReader& TrajectoryReader::operator=(TrajectoryReader&&) noexcept = default;
TrajectoryReader::~TrajectoryReader() = default;

const TrajectoryInfo& TrajectoryReader::info() const {
  return impl_->info;
}
std::size_t TrajectoryReader::frame_count() const {
  return impl_->info.frame_count;
}
const std::vector<double>& TrajectoryReader::times() const {
  return impl_->times;
}

Frame TrajectoryReader::read_frame(std::size_t index) const {
  const Impl& r = *impl_;
  if (index >= r.info.frame_count) {
    r.fail(r.position.path + "/value",
           "expected a frame index below " + num(r.info.frame_count) + ", found " + num(index));
  }
  const std::size_t n = r.info.particle_count;
  const std::size_t d = static_cast<std::size_t>(r.info.file_dimension);
  Frame frame;
  frame.step = r.steps[index];
  frame.time = r.times[index];
  frame.box = r.edges_time_dependent ? r.boxes[index] : r.boxes.front();

  std::vector<double> buffer(n * d);
  // The checksum of the rows as stored (data-schema/on-disk.md, "Checksums").
  uLong crc = crc32_z(0, Z_NULL, 0);
  const auto read_vectors = [&](const Element& e, std::vector<Eigen::Vector2d>& out) {
    const std::string path = e.path + "/value";
    detail::read_rows(e.value.get(), H5T_NATIVE_DOUBLE, index, 1, buffer.data());
    crc =
        crc32_z(crc, reinterpret_cast<const Bytef*>(buffer.data()), buffer.size() * sizeof(double));
    // Quasi-2D: z must stay at the first frame's value; the velocity z is dropped unchecked.
    if (d == 3 && &e == &r.position) r.check_z(buffer, index, path);
    out.resize(n);
    for (std::size_t i = 0; i < n; ++i) {
      out[i] = {buffer[d * i], buffer[d * i + 1]};
      if (!out[i].allFinite()) {
        r.fail(path, "expected finite values, found (" + real(out[i].x()) + ", " +
                         real(out[i].y()) + ") for particle " + num(i) + " at frame " + num(index));
      }
    }
  };
  read_vectors(r.position, frame.position);
  if (r.velocity.value) read_vectors(r.velocity, frame.velocity);
  if (r.image.value) {
    std::vector<std::int32_t> counters(n * d);
    detail::read_rows(r.image.value.get(), H5T_NATIVE_INT32, index, 1, counters.data());
    crc = crc32_z(crc, reinterpret_cast<const Bytef*>(counters.data()),
                  counters.size() * sizeof(std::int32_t));
    if (r.info.has_image) {
      frame.image.resize(n);
      for (std::size_t i = 0; i < n; ++i) frame.image[i] = {counters[d * i], counters[d * i + 1]};
    }
  }
  if (r.checksummed() && crc != r.checksums[4 * index + 1]) {
    r.fail(r.position.path + "/value",
           "expected the rows of position, velocity and image at frame " + num(index) +
               " to match their checksum in " + str(layout::frame_checksums) +
               ", found them changed (damaged data)");
  }
  r.check_frame(frame, index);
  // Frame positions are in [0, L); files written by others may use another origin. Wrapping
  // keeps the unwrapped position (r + image L) unchanged when the file has image counters.
  for (std::size_t i = 0; i < n; ++i) {
    for (int a = 0; a < 2; ++a) {
      double& x = frame.position[i][a];
      const double length = frame.box[a];
      if (x >= 0.0 && x < length) continue;
      const double shift = std::floor(x / length);
      if (!(std::abs(shift) < 1e9)) {
        r.fail(r.position.path + "/value",
               "expected positions within 1e9 box lengths of the box, found " + real(x) +
                   " for particle " + num(i) + " at frame " + num(index));
      }
      x -= shift * length;
      if (x >= length) x = 0.0;  // x was a tiny negative number that rounded up to L
      if (!frame.image.empty()) frame.image[i][a] += static_cast<int>(shift);
    }
  }
  return frame;
}

std::vector<std::string> TrajectoryReader::observable_names() const {
  const Impl& r = *impl_;
  std::vector<std::string> names;
  const hid_t f = r.file.get();
  if (detail::kind_of(f, str(layout::observables)) != ObjectKind::group) return names;
  Handle obs = detail::open_group(f, str(layout::observables));
  for (const std::string& name : detail::children(obs.get())) {
    if (detail::kind_of(obs.get(), name + "/value") == ObjectKind::dataset) names.push_back(name);
  }
  return names;
}

bool TrajectoryReader::has_observable(const std::string& name) const {
  const std::vector<std::string> names = observable_names();
  return std::find(names.begin(), names.end(), name) != names.end();
}

std::vector<double> TrajectoryReader::observable(const std::string& name) const {
  const Impl& r = *impl_;
  const std::string path = str(layout::observables) + "/" + name + "/value";
  if (name.empty() || detail::kind_of(r.file.get(), path) != ObjectKind::dataset) {
    r.fail(path, "expected an observable series, found nothing");
  }
  Handle value = detail::open_dataset(r.file.get(), path);
  const std::vector<hsize_t> shape = detail::shape_of(value.get());
  if (shape.size() != 1 || shape[0] < r.info.frame_count) {
    r.fail(path, "expected shape [" + num(r.info.frame_count) + "] (one value per frame), found " +
                     detail::describe_shape(shape));
  }
  if (detail::type_class_of(value.get()) != H5T_FLOAT &&
      detail::type_class_of(value.get()) != H5T_INTEGER) {
    r.fail(path, "expected numeric values, found " + detail::describe_type(value.get()));
  }
  std::vector<double> values(r.info.frame_count);
  detail::read_rows(value.get(), H5T_NATIVE_DOUBLE, 0, values.size(), values.data());
  return values;
}

Parameters TrajectoryReader::parameters() const {
  const Impl& r = *impl_;
  if (detail::kind_of(r.file.get(), str(layout::parameters)) != ObjectKind::group) return {};
  Handle group = detail::open_group(r.file.get(), str(layout::parameters));
  Parameters parameters = detail::read_parameters(group.get());
  // Accelerated runs of schema 1.5 and earlier redrew both partners always: P = 1.
  namespace keys = parameter_keys;
  const auto model = parameters.find(std::string(keys::forcing_model));
  if (model != parameters.end() && model->second == ParameterValue(std::string("accelerated"))) {
    parameters.try_emplace(std::string(keys::forcing_redraw_probability), 1.0);
  }
  return parameters;
}

std::optional<ParameterValue> TrajectoryReader::parameter(const std::string& key) const {
  const Parameters all = parameters();
  const auto it = all.find(key);
  if (it == all.end()) return std::nullopt;
  return it->second;
}

bool TrajectoryReader::has_collision_log() const {
  return detail::kind_of(impl_->file.get(), str(layout::collisions)) == ObjectKind::group;
}

std::vector<CollisionRecord> TrajectoryReader::read_collisions(std::size_t first,
                                                               std::size_t last) const {
  const Impl& r = *impl_;
  last = std::min(last, r.info.collision_count);
  if (!has_collision_log() || first >= last) return {};
  // Rows [lo, hi) are read: whole frames where the file has checksums (each frame's rows are
  // checked against its checksum), else one row before `first` for the time order.
  std::size_t lo = first == 0 ? 0 : first - 1;
  std::size_t hi = last;
  std::size_t frame_a = 0, frame_b = 0;
  if (r.checksummed()) {
    const std::size_t frames = r.info.frame_count;
    const auto end_of = [&](std::size_t k) {
      return static_cast<std::size_t>(r.collision_rows_until(k));
    };
    while (frame_a + 1 < frames && end_of(frame_a) <= first) ++frame_a;
    frame_b = frame_a;
    while (frame_b + 1 < frames && end_of(frame_b) < last) ++frame_b;
    lo = frame_a == 0 ? 0 : end_of(frame_a - 1);
    hi = end_of(frame_b);
  }
  const std::size_t m = hi - lo;
  const hid_t f = r.file.get();
  const std::string t = str(layout::collisions) + "/";
  const auto column = [&](std::string_view name) {
    Handle d = detail::open_dataset(f, t + str(name));
    std::vector<double> values(m);
    detail::read_rows(d.get(), H5T_NATIVE_DOUBLE, lo, m, values.data());
    return values;
  };
  const std::vector<double> time = column(layout::collision_time);
  const std::vector<double> approach = column(layout::collision_approach_speed);
  const std::vector<double> relative = column(layout::collision_relative_speed);
  const std::vector<double> restitution = column(layout::collision_restitution);
  const std::vector<double> impulse = column(layout::collision_impulse);
  std::vector<std::int32_t> pair(2 * m);
  {
    Handle d = detail::open_dataset(f, t + str(layout::collision_pair));
    const std::vector<hsize_t> shape = detail::shape_of(d.get());
    if (shape.size() != 2 || shape[1] != 2) {
      r.fail(t + str(layout::collision_pair),
             "expected shape [C][2], found " + detail::describe_shape(shape));
    }
    detail::read_rows(d.get(), H5T_NATIVE_INT32, lo, m, pair.data());
  }
  if (r.checksummed()) {
    // Column by column, as the writer summed them (data-schema/on-disk.md, "Checksums").
    for (std::size_t k = frame_a; k <= frame_b; ++k) {
      const std::size_t a = (k == 0 ? 0 : r.collision_rows_until(k - 1)) - lo;
      const std::size_t b = r.collision_rows_until(k) - lo;
      const auto sum = [&](uLong crc, const auto& values, std::size_t per_row) {
        return crc32_z(crc, reinterpret_cast<const Bytef*>(values.data() + per_row * a),
                       (b - a) * per_row * sizeof(values[0]));
      };
      uLong crc = crc32_z(0, Z_NULL, 0);
      crc = sum(crc, time, 1);
      crc = sum(crc, pair, 2);
      crc = sum(crc, approach, 1);
      crc = sum(crc, relative, 1);
      crc = sum(crc, restitution, 1);
      crc = sum(crc, impulse, 1);
      if (crc != r.checksums[4 * k + 3]) {
        r.fail(str(layout::collisions),
               "expected collision rows " + num(a + lo) + " to " + num(b + lo) + " (frame " +
                   num(k) + ") to match their checksum in " + str(layout::frame_checksums) +
                   ", found them changed (damaged data)");
      }
    }
  }
  std::vector<CollisionRecord> records;
  records.reserve(last - first);
  for (std::size_t k = 0; k < m; ++k) {
    const CollisionRecord record{time[k],     pair[2 * k],    pair[2 * k + 1], approach[k],
                                 relative[k], restitution[k], impulse[k]};
    r.check_collision(record, lo + k);
    if (k > 0 && !(time[k] >= time[k - 1])) {
      r.fail(t + str(layout::collision_time), "expected non-decreasing times, found " +
                                                  real(time[k]) + " at row " + num(lo + k) +
                                                  " after " + real(time[k - 1]));
    }
    if (lo + k >= first && lo + k < last) records.push_back(record);
  }
  return records;
}

std::vector<std::uint64_t> TrajectoryReader::checkpoint(std::size_t frame) const {
  const Impl& r = *impl_;
  const hid_t f = r.file.get();
  const std::string path = str(layout::checkpoint_state);
  if (detail::kind_of(f, path) != ObjectKind::dataset) return {};
  if (frame >= r.info.frame_count) {
    r.fail(path,
           "expected a frame index below " + num(r.info.frame_count) + ", found " + num(frame));
  }
  Handle d = detail::open_dataset(f, path);
  const std::vector<hsize_t> shape = detail::shape_of(d.get());
  if (shape.size() != 2)
    r.fail(path, "expected shape [F][W], found " + detail::describe_shape(shape));
  std::vector<std::uint64_t> words(static_cast<std::size_t>(shape[1]));
  detail::read_rows(d.get(), H5T_NATIVE_UINT64, frame, 1, words.data());
  return words;
}

}  // namespace gran::formats
