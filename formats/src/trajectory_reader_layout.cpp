// TrajectoryReader, part 1: recognising and checking the layout of a file at open (gran's own
// files and foreign H5MD; see trajectory_reader.cpp for the list of accepted layouts).

#include <algorithm>
#include <cmath>
#include <sstream>

#include "layout.hpp"
#include "trajectory_reader_impl.hpp"

namespace gran::formats {

using detail::Handle;
using detail::ObjectKind;
using namespace reader_detail;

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
      for (const std::int64_t v : version) {
        if (!found.empty()) found += '.';
        found += std::to_string(v);
      }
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

void TrajectoryReader::Impl::check_times() {
  const std::string path = group + "/position/time";
  if (times.size() > 1 && std::isfinite(times.front()) &&
      std::all_of(times.begin(), times.end(), [&](double t) { return t == times.front(); })) {
    info.times_known = false;
    info.warnings.push_back(path + ": every frame has time " + real(times.front()) +
                            ": times are unknown (analyses that need them refuse the file)");
    return;
  }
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
  const auto changed = std::find_if(boxes.begin(), boxes.end(),
                                    [&](const Eigen::Vector2d& b) { return b != boxes.front(); });
  info.box_is_constant = changed == boxes.end();
  // gran-sim's box never changes, so in its own files a box that does is damage: refused,
  // rather than analysed frame by frame as a box that changed.
  if (own_file && !info.box_is_constant) {
    fail(path, "expected gran-sim's constant box, (" + real(boxes.front().x()) + ", " +
                   real(boxes.front().y()) + ") at frame 0, found (" + real(changed->x()) + ", " +
                   real(changed->y()) + ") at frame " +
                   num(static_cast<std::size_t>(changed - boxes.begin())));
  }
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

}  // namespace gran::formats
