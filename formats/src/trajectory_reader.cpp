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

#include <algorithm>
#include <cmath>
#include <sstream>

#include "gran/formats/error.hpp"
#include "hdf5_io.hpp"
#include "layout.hpp"
#include "parameters_io.hpp"

namespace gran::formats {

using detail::Handle;
using detail::ObjectKind;

namespace {

std::string str(std::string_view s) {
  return std::string(s);
}
std::string num(std::size_t v) {
  return std::to_string(v);
}
std::string real(double v) {
  std::ostringstream out;
  out.precision(17);
  out << v;
  return out.str();
}

/// One time-dependent element: the value dataset and its own step/time datasets.
struct Element {
  std::string path;  ///< group path, e.g. /particles/disks/position
  Handle value;
  std::vector<hsize_t> shape;
};

}  // namespace

struct TrajectoryReader::Impl {
  TrajectoryInfo info;
  std::string file_name;
  Handle file;
  std::string group;  ///< particles group path
  bool own_file = false;

  Element position, velocity, image;
  bool edges_time_dependent = false;
  std::vector<Eigen::Vector2d> boxes;  ///< per frame (or one entry for a fixed box)
  double z_value = 0.0;                ///< dimension 3 only: the constant z of the first frame
  bool warned_wrap = false;

  std::vector<double> times;
  std::vector<std::int64_t> steps;

  [[noreturn]] void fail(const std::string& hdf5_path, const std::string& what) const {
    throw FormatError(file_name, hdf5_path, what);
  }

  void open_h5md();
  void choose_particles_group();
  void open_box(hsize_t& frames);
  Element open_element(const std::string& name, bool required, H5T_class_t expected_class);
  void read_sampling(const Element& e, std::vector<double>& t, std::vector<std::int64_t>& s,
                     bool& float32_time) const;
  void check_same_sampling(const Element& e, std::size_t frames) const;
  void check_times() const;
  void read_box_rows(hid_t edges, const std::string& path, std::size_t frames);
  void read_diameter();
  void check_z(const std::vector<double>& xyz, std::size_t frame, const std::string& path) const;
};

void TrajectoryReader::Impl::open_h5md() {
  const hid_t f = file.get();
  if (detail::kind_of(f, "/h5md") != ObjectKind::group) {
    fail("/h5md", "expected the H5MD root group, found nothing (not an H5MD file)");
  }
  Handle h5md = detail::open_group(f, "/h5md");
  const std::vector<std::int64_t> version = detail::read_int_array_attribute(h5md.get(), "version");
  if (version.size() != 2 || version[0] != 1 || (version[1] != 0 && version[1] != 1)) {
    std::string found = "nothing";
    if (!version.empty()) {
      found.clear();
      for (const std::int64_t v : version) found += (found.empty() ? "" : ".") + std::to_string(v);
    }
    fail("/h5md@version", "expected H5MD version 1.0 or 1.1, found " + found);
  }
  info.h5md_version = std::to_string(version[0]) + "." + std::to_string(version[1]);
  if (detail::kind_of(f, "/h5md/creator") == ObjectKind::group) {
    Handle creator = detail::open_group(f, "/h5md/creator");
    const std::string name = detail::read_string_attribute(creator.get(), "name").value_or("");
    const std::string ver = detail::read_string_attribute(creator.get(), "version").value_or("");
    info.creator = ver.empty() ? name : name + " " + ver;
  }
  if (detail::kind_of(f, str(layout::module_group)) == ObjectKind::group) {
    own_file = true;
    Handle module = detail::open_group(f, str(layout::module_group));
    const std::string where = str(layout::module_group) + "@version";
    std::int64_t major = -1;
    std::int64_t minor = 0;
    const H5T_class_t cls = detail::attribute_class(module.get(), "version");
    if (cls == H5T_STRING) {
      const std::string text = detail::read_string_attribute(module.get(), "version").value();
      std::istringstream in(text);
      char dot = 0;
      in >> major >> dot >> minor;
      if (!in || dot != '.') fail(where, "expected a version like \"1.0\", found \"" + text + "\"");
    } else if (const auto pair = cls == H5T_INTEGER
                                     ? detail::read_int_array_attribute(module.get(), "version")
                                     : std::vector<std::int64_t>{};
               pair.size() == 2) {
      major = pair[0];
      minor = pair[1];
    } else {
      fail(where, "expected the gran schema version (int[2]), found nothing");
    }
    info.schema_version = std::to_string(major) + "." + std::to_string(minor);
    if (major > layout::schema_major) {
      fail(where, "expected gran schema version " + std::to_string(layout::schema_major) +
                      ".x or older (this build reads up to " +
                      std::to_string(layout::schema_major) + "." +
                      std::to_string(layout::schema_minor) + "), found " + info.schema_version);
    }
  }
}

void TrajectoryReader::Impl::choose_particles_group() {
  const hid_t f = file.get();
  if (detail::kind_of(f, "/particles") != ObjectKind::group) {
    fail("/particles", "expected the H5MD particles group, found nothing");
  }
  Handle particles = detail::open_group(f, "/particles");
  const std::vector<std::string> names = detail::children(particles.get());
  const bool has_primary =
      std::find(names.begin(), names.end(), str(layout::primary_name)) != names.end();
  std::string first_dim3;
  std::string found;
  for (const std::string& name : names) {
    if (own_file && has_primary && name == layout::view_name) continue;
    const std::string path = "/particles/" + name;
    if (detail::kind_of(f, path + "/box") != ObjectKind::group) continue;
    Handle box = detail::open_group(f, path + "/box");
    const std::vector<std::int64_t> dim = detail::read_int_array_attribute(box.get(), "dimension");
    const std::int64_t d = dim.size() == 1 ? dim[0] : -1;
    found += (found.empty() ? "" : ", ") + name + " (dimension " + std::to_string(d) + ")";
    if (d == 2) {
      group = path;
      info.file_dimension = 2;
      return;
    }
    if (d == 3 && first_dim3.empty() &&
        detail::kind_of(f, path + "/position") == ObjectKind::group) {
      first_dim3 = path;
    }
  }
  if (first_dim3.empty()) {
    fail("/particles", "expected a particles group whose box has dimension 2 or 3, found " +
                           (found.empty() ? std::string("no group with a box") : found));
  }
  group = first_dim3;
  info.file_dimension = 3;
}

Element TrajectoryReader::Impl::open_element(const std::string& name, bool required,
                                             H5T_class_t expected_class) {
  Element e;
  e.path = group + "/" + name;
  const hid_t f = file.get();
  const ObjectKind kind = detail::kind_of(f, e.path);
  if (kind == ObjectKind::none && !required) return e;
  if (kind != ObjectKind::group || detail::kind_of(f, e.path + "/value") != ObjectKind::dataset) {
    fail(e.path, std::string("expected a time-dependent element (group with step, time, value), "
                             "found ") +
                     (kind == ObjectKind::none    ? "nothing"
                      : kind == ObjectKind::group ? "a group without a value dataset"
                                                  : "a dataset"));
  }
  e.value = detail::open_dataset(f, e.path + "/value");
  e.shape = detail::shape_of(e.value.get());
  const std::size_t d = static_cast<std::size_t>(info.file_dimension);
  if (e.shape.size() != 3 || e.shape[2] != d) {
    fail(e.path + "/value",
         "expected shape [F][N][" + num(d) + "], found " + detail::describe_shape(e.shape));
  }
  const H5T_class_t cls = detail::type_class_of(e.value.get());
  if (cls != expected_class) {
    fail(e.path + "/value", std::string("expected ") +
                                (expected_class == H5T_FLOAT ? "floating-point" : "integer") +
                                " data, found " + detail::describe_type(e.value.get()));
  }
  return e;
}

void TrajectoryReader::Impl::read_sampling(const Element& e, std::vector<double>& t,
                                           std::vector<std::int64_t>& s, bool& float32_time) const {
  const hid_t f = file.get();
  const std::string time_path = e.path + "/time";
  const std::string step_path = e.path + "/step";
  if (detail::kind_of(f, time_path) != ObjectKind::dataset) {
    fail(time_path, "expected a time dataset, found nothing");
  }
  const hsize_t rows = e.shape.empty() ? 0 : e.shape[0];
  Handle time = detail::open_dataset(f, time_path);
  if (detail::type_class_of(time.get()) != H5T_FLOAT &&
      detail::type_class_of(time.get()) != H5T_INTEGER) {
    fail(time_path, "expected a numeric time, found " + detail::describe_type(time.get()));
  }
  float32_time =
      detail::type_class_of(time.get()) == H5T_FLOAT && detail::type_size_of(time.get()) < 8;
  const std::vector<hsize_t> time_shape = detail::shape_of(time.get());
  if (time_shape.empty()) {
    // Fixed interval (H5MD): time = offset + k * interval.
    const double interval = detail::read_doubles(time.get()).at(0);
    double offset = 0.0;
    if (detail::has_attribute(time.get(), "offset")) {
      Handle attr = detail::attribute_handle(H5Aopen(time.get(), "offset", H5P_DEFAULT));
      H5Aread(attr.get(), H5T_NATIVE_DOUBLE, &offset);
    }
    t.resize(static_cast<std::size_t>(rows));
    for (std::size_t k = 0; k < t.size(); ++k) t[k] = offset + static_cast<double>(k) * interval;
  } else if (time_shape.size() == 1) {
    t = detail::read_series_doubles(time.get());
  } else {
    fail(time_path, "expected shape [F] or scalar, found " + detail::describe_shape(time_shape));
  }
  s.clear();
  if (detail::kind_of(f, step_path) == ObjectKind::dataset) {
    Handle step = detail::open_dataset(f, step_path);
    const std::vector<hsize_t> step_shape = detail::shape_of(step.get());
    if (step_shape.empty()) {
      const std::int64_t interval = detail::read_int64s(step.get()).at(0);
      std::int64_t offset = 0;
      if (detail::has_attribute(step.get(), "offset")) {
        Handle attr = detail::attribute_handle(H5Aopen(step.get(), "offset", H5P_DEFAULT));
        H5Aread(attr.get(), H5T_NATIVE_INT64, &offset);
      }
      s.resize(static_cast<std::size_t>(rows));
      for (std::size_t k = 0; k < s.size(); ++k) {
        s[k] = offset + static_cast<std::int64_t>(k) * interval;
      }
    } else if (step_shape.size() == 1) {
      s = detail::read_series_int64s(step.get());
    } else {
      fail(step_path, "expected shape [F] or scalar, found " + detail::describe_shape(step_shape));
    }
  } else {
    s.resize(t.size());
    for (std::size_t k = 0; k < s.size(); ++k) s[k] = static_cast<std::int64_t>(k);
  }
}

void TrajectoryReader::Impl::check_same_sampling(const Element& e, std::size_t frames) const {
  std::vector<double> t;
  std::vector<std::int64_t> s;
  bool f32 = false;
  read_sampling(e, t, s, f32);
  if (t.size() < frames) {
    fail(e.path + "/time", "expected at least " + num(frames) + " times, found " + num(t.size()));
  }
  for (std::size_t k = 0; k < frames; ++k) {
    if (t[k] != times[k]) {
      fail(e.path + "/time", "expected the position sampling (time " + real(times[k]) +
                                 " at frame " + num(k) + "), found " + real(t[k]));
    }
  }
}

void TrajectoryReader::Impl::check_times() const {
  const std::string path = group + "/position/time";
  for (std::size_t k = 0; k < times.size(); ++k) {
    if (!std::isfinite(times[k])) {
      fail(path, "expected finite times, found " + real(times[k]) + " at frame " + num(k));
    }
    if (k > 0 && !(times[k] > times[k - 1])) {
      fail(path, "expected strictly increasing times, found " + real(times[k]) + " at frame " +
                     num(k) + " after " + real(times[k - 1]));
    }
  }
}

void TrajectoryReader::Impl::read_box_rows(hid_t edges, const std::string& path,
                                           std::size_t frames) {
  const std::vector<hsize_t> shape = detail::shape_of(edges);
  const std::size_t d = static_cast<std::size_t>(info.file_dimension);
  const std::size_t lead = edges_time_dependent ? 1 : 0;
  const bool vector = shape.size() == lead + 1 && shape[lead] == d;
  const bool matrix = shape.size() == lead + 2 && shape[lead] == d && shape[lead + 1] == d;
  if (!vector && !matrix) {
    fail(path, "expected edges of shape " + std::string(edges_time_dependent ? "[F]" : "") + "[" +
                   num(d) + "] or " + (edges_time_dependent ? "[F]" : "") + "[" + num(d) + "][" +
                   num(d) + "], found " + detail::describe_shape(shape));
  }
  if (detail::type_class_of(edges) != H5T_FLOAT && detail::type_class_of(edges) != H5T_INTEGER) {
    fail(path, "expected numeric edges, found " + detail::describe_type(edges));
  }
  const std::size_t per_row = vector ? d : d * d;
  const std::size_t rows = edges_time_dependent ? frames : 1;
  std::vector<double> values(rows * per_row);
  if (edges_time_dependent) {
    detail::read_rows(edges, H5T_NATIVE_DOUBLE, 0, rows, values.data());
  } else {
    detail::read_all(edges, H5T_NATIVE_DOUBLE, values.data());
  }
  boxes.resize(rows);
  for (std::size_t k = 0; k < rows; ++k) {
    const double* row = values.data() + k * per_row;
    if (matrix) {
      for (std::size_t a = 0; a < d; ++a) {
        for (std::size_t b = 0; b < d; ++b) {
          if (a != b && row[a * d + b] != 0.0) {
            fail(path, "expected a diagonal (rectangular) box matrix, found element [" + num(a) +
                           "][" + num(b) + "] = " + real(row[a * d + b]) + " at frame " + num(k));
          }
        }
      }
      boxes[k] = {row[0], row[d + 1]};
    } else {
      boxes[k] = {row[0], row[1]};
    }
    if (!(boxes[k].x() > 0.0) || !(boxes[k].y() > 0.0) || !boxes[k].allFinite()) {
      fail(path, "expected positive finite edges, found (" + real(boxes[k].x()) + ", " +
                     real(boxes[k].y()) + ") at frame " + num(k));
    }
  }
  info.box_is_constant = std::all_of(boxes.begin(), boxes.end(),
                                     [&](const Eigen::Vector2d& b) { return b == boxes.front(); });
  if (!boxes.empty()) info.first_box = boxes.front();
}

void TrajectoryReader::Impl::open_box(hsize_t& frames) {
  const hid_t f = file.get();
  const std::string box_path = group + "/box";
  Handle box = detail::open_group(f, box_path);
  const std::vector<std::string> boundary =
      detail::read_string_array_attribute(box.get(), "boundary");
  const std::size_t d = static_cast<std::size_t>(info.file_dimension);
  if (boundary.size() != d) {
    fail(box_path + "@boundary", "expected " + num(d) + " strings, found " + num(boundary.size()));
  }
  for (std::size_t a = 0; a < 2; ++a) {
    if (boundary[a] != "periodic") {
      fail(box_path + "@boundary",
           "expected \"periodic\" in x and y, found \"" + boundary[a] + "\" for axis " + num(a));
    }
  }
  const std::string edges_path = box_path + "/edges";
  const ObjectKind kind = detail::kind_of(f, edges_path);
  if (kind == ObjectKind::dataset) {
    edges_time_dependent = false;
    Handle edges = detail::open_dataset(f, edges_path);
    read_box_rows(edges.get(), edges_path, 0);
  } else if (kind == ObjectKind::group) {
    edges_time_dependent = true;
    Handle edges = detail::open_dataset(f, edges_path + "/value");
    const std::vector<hsize_t> shape = detail::shape_of(edges.get());
    if (shape.empty()) {
      fail(edges_path + "/value", "expected shape [F][" + num(d) + "], found a scalar");
    }
    frames = std::min(frames, shape[0]);
  } else {
    fail(edges_path, "expected box edges (a dataset or a time-dependent group), found nothing");
  }
}

void TrajectoryReader::Impl::read_diameter() {
  const hid_t f = file.get();
  const std::size_t n = info.particle_count;
  const auto first_of = [&](const std::string& path) -> std::optional<double> {
    if (detail::kind_of(f, path) != ObjectKind::dataset) return std::nullopt;
    Handle d = detail::open_dataset(f, path);
    const std::vector<double> v = detail::read_doubles(d.get());
    if (v.empty()) return std::nullopt;
    if (detail::shape_of(d.get()).size() == 1 && v.size() != n) {
      fail(path, "expected " + num(n) + " values (one per particle), found " + num(v.size()));
    }
    if (std::any_of(v.begin(), v.end(), [&](double x) { return x != v.front(); })) {
      info.warnings.push_back(path + ": particle sizes differ; using the first (" +
                              real(v.front()) + ")");
    }
    return v.front();
  };
  if (const auto d = first_of(group + "/diameter")) {
    info.diameter = *d;
  } else if (const auto r = first_of(group + "/radius")) {
    info.diameter = 2.0 * *r;
  }
  if (!(info.diameter > 0.0) || !std::isfinite(info.diameter)) {
    fail(group + "/diameter", "expected a positive finite diameter, found " + real(info.diameter));
  }
}

void TrajectoryReader::Impl::check_z(const std::vector<double>& xyz, std::size_t frame,
                                     const std::string& path) const {
  for (std::size_t i = 0; i < info.particle_count; ++i) {
    const double z = xyz[3 * i + 2];
    if (std::abs(z - z_value) > 1e-9 * std::max(1.0, std::abs(z_value))) {
      fail(path, "expected constant z = " + real(z_value) + " (quasi-2D), found z = " + real(z) +
                     " for particle " + num(i) + " at frame " + num(frame));
    }
  }
}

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
  r.info.has_image = r.image.value.valid();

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
  const auto read_vectors = [&](const Element& e, std::vector<Eigen::Vector2d>& out) {
    const std::string path = e.path + "/value";
    detail::read_rows(e.value.get(), H5T_NATIVE_DOUBLE, index, 1, buffer.data());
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
    frame.image.resize(n);
    for (std::size_t i = 0; i < n; ++i) frame.image[i] = {counters[d * i], counters[d * i + 1]};
  }
  // Frame positions are in [0, L); files written by others may use another origin. Wrapping
  // keeps the unwrapped position (r + image L) unchanged when the file has image counters.
  for (std::size_t i = 0; i < n; ++i) {
    for (int a = 0; a < 2; ++a) {
      double& x = frame.position[i][a];
      const double length = frame.box[a];
      if (x >= 0.0 && x < length) continue;
      const double shift = std::floor(x / length);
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
  return detail::read_parameters(group.get());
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
  const std::size_t m = last - first;
  const hid_t f = r.file.get();
  const std::string t = str(layout::collisions) + "/";
  const auto column = [&](std::string_view name) {
    Handle d = detail::open_dataset(f, t + str(name));
    std::vector<double> values(m);
    detail::read_rows(d.get(), H5T_NATIVE_DOUBLE, first, m, values.data());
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
    detail::read_rows(d.get(), H5T_NATIVE_INT32, first, m, pair.data());
  }
  std::vector<CollisionRecord> records(m);
  for (std::size_t k = 0; k < m; ++k) {
    records[k] = {time[k],     pair[2 * k],    pair[2 * k + 1], approach[k],
                  relative[k], restitution[k], impulse[k]};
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
