#include "numpy_views.hpp"

#include <Python.h>

#include <cmath>
#include <cstdint>
#include <iomanip>
#include <numbers>
#include <sstream>
#include <variant>

namespace gran::python {

DebugCounters& debug_counters() {
  static DebugCounters counters;
  return counters;
}

void count_gil_state() {
  if (PyGILState_Check() != 0) {
    ++debug_counters().calls_with_gil;
  } else {
    ++debug_counters().calls_without_gil;
  }
}

namespace {

std::string shape_text(const py::array& array) {
  std::string text = "(";
  for (py::ssize_t d = 0; d < array.ndim(); ++d) {
    if (d > 0) text += ", ";
    text += std::to_string(array.shape(d));
  }
  return text + (array.ndim() == 1 ? ",)" : ")");
}

void check_finite(std::span<const Eigen::Vector2d> points, const std::string& name) {
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (!std::isfinite(points[i].x()) || !std::isfinite(points[i].y())) {
      throw py::value_error(name + ": expected finite values, found " +
                            std::to_string(points[i].x()) + ", " + std::to_string(points[i].y()) +
                            " in row " + std::to_string(i));
    }
  }
}

/// Coordinates: float32 or float64 only. Integer positions and velocities would be rounded or
/// truncated data, and float16 keeps 3 significant digits (0.01 sigma at L = 20): both are
/// refused rather than converted silently.
py::array as_coordinate_array(const py::handle& object, const std::string& name) {
  py::array array = py::array::ensure(object);
  if (!array) throw py::type_error(name + ": expected an array of float32 or float64");
  if (!array.dtype().is(py::dtype::of<double>()) && !array.dtype().is(py::dtype::of<float>())) {
    throw py::type_error(name + ": expected float32 or float64 values, found dtype " +
                         py::str(array.dtype()).cast<std::string>());
  }
  return array;
}

/// A box: float32, float64 or integers (an edge of 20 is exact as an int).
py::array as_box_array(const py::handle& object, const std::string& name) {
  py::array array = py::array::ensure(object);
  if (!array) throw py::type_error(name + ": expected a number or an array of numbers");
  const char kind = array.dtype().kind();
  const bool accepted = array.dtype().is(py::dtype::of<double>()) ||
                        array.dtype().is(py::dtype::of<float>()) || kind == 'i' || kind == 'u';
  if (!accepted) {
    throw py::type_error(name +
                         ": expected float32, float64 or integer edge lengths, found "
                         "dtype " +
                         py::str(array.dtype()).cast<std::string>());
  }
  return array;
}

std::string real_text(double x) {
  std::ostringstream out;
  out << std::setprecision(6) << x;
  return out.str();
}

}  // namespace

Points Points::from(const py::handle& object, const std::string& name) {
  const py::array array = as_coordinate_array(object, name);
  if (array.ndim() != 2 || (array.shape(1) != 2 && array.shape(1) != 3)) {
    throw py::value_error(name + ": expected an N x 2 or N x 3 array, found shape " +
                          shape_text(array));
  }
  const auto n = static_cast<std::size_t>(array.shape(0));
  Points points;
  const bool in_place =
      array.dtype().is(py::dtype::of<double>()) && array.shape(1) == 2 &&
      (array.flags() & py::array::c_style) != 0 &&
      reinterpret_cast<std::uintptr_t>(array.data()) % alignof(Eigen::Vector2d) == 0;
  if (in_place) {
    points.owner_ = array;
    points.view_ = {static_cast<const Eigen::Vector2d*>(array.data()), n};
  } else {
    ++debug_counters().input_copies;
    const auto converted = py::array_t<double, py::array::forcecast>::ensure(array);
    const auto values = converted.unchecked<2>();
    points.copy_.resize(n);
    for (std::size_t i = 0; i < n; ++i) {
      const auto row = static_cast<py::ssize_t>(i);
      points.copy_[i] = {values(row, 0), values(row, 1)};
    }
    points.view_ = points.copy_;
  }
  check_finite(points.view_, name);
  return points;
}

Eigen::Vector2d box_from(const py::handle& object, const std::string& name) {
  const auto array = py::array_t<double, py::array::forcecast>::ensure(as_box_array(object, name));
  Eigen::Vector2d box;
  if (array.ndim() == 0) {
    box.setConstant(*array.data());
  } else if (array.ndim() == 1 && (array.shape(0) == 2 || array.shape(0) == 3)) {
    box = {array.at(0), array.at(1)};
  } else {
    throw py::value_error(name + ": expected L, [Lx, Ly] or [Lx, Ly, Lz] in sigma, found shape " +
                          shape_text(array));
  }
  if (!(box.x() > 0.0) || !(box.y() > 0.0) || !std::isfinite(box.x()) || !std::isfinite(box.y())) {
    throw py::value_error(name + ": expected positive finite edge lengths, found " +
                          std::to_string(box.x()) + ", " + std::to_string(box.y()));
  }
  return box;
}

void check_box_holds(const Eigen::Vector2d& box, std::size_t particles, const std::string& name) {
  constexpr double max_packing = std::numbers::pi / (2.0 * std::numbers::sqrt3);
  const double disk_area = static_cast<double>(particles) * std::numbers::pi / 4.0;
  if (!(disk_area <= max_packing * box.x() * box.y() * (1.0 + 1e-9))) {
    throw py::value_error(name + ": expected a box that holds " + std::to_string(particles) +
                          " disks of diameter 1 sigma (packing fraction at most " +
                          real_text(max_packing) + "), found edges " + real_text(box.x()) + ", " +
                          real_text(box.y()) + " sigma, packing fraction " +
                          real_text(disk_area / (box.x() * box.y())));
  }
}

void check_within_box(const Points& positions, const Eigen::Vector2d& box,
                      const std::string& name) {
  const std::span<const Eigen::Vector2d> p = positions.view();
  for (std::size_t i = 0; i < p.size(); ++i) {
    for (int a = 0; a < 2; ++a) {
      if (!(std::abs(std::floor(p[i][a] / box[a])) < 1e9)) {
        throw py::value_error(name +
                              ": expected positions within 1e9 box lengths of the box, "
                              "found " +
                              real_text(p[i].x()) + ", " + real_text(p[i].y()) + " in row " +
                              std::to_string(i) + " (box " + real_text(box.x()) + ", " +
                              real_text(box.y()) + " sigma)");
      }
    }
  }
}

void check_speeds(const Points& velocities, const std::string& name) {
  constexpr double max_speed = 1e150;
  const std::span<const Eigen::Vector2d> v = velocities.view();
  for (std::size_t i = 0; i < v.size(); ++i) {
    if (!(v[i].cwiseAbs().maxCoeff() <= max_speed)) {
      throw py::value_error(name +
                            ": expected speeds below 1e150 v0 (a finite kinetic energy), "
                            "found " +
                            real_text(v[i].x()) + ", " + real_text(v[i].y()) + " in row " +
                            std::to_string(i));
    }
  }
}

FrameArrays frame_arrays(const Eigen::Vector2d& box, const py::handle& positions,
                         const py::handle& velocities, const std::string& prefix) {
  FrameArrays f{Points::from(positions, prefix + "positions"),
                Points::from(velocities, prefix + "velocities")};
  check_rows(f.velocities, f.positions.size(), prefix + "velocities", prefix + "positions");
  check_box_holds(box, f.positions.size(), "box");
  check_within_box(f.positions, box, prefix + "positions");
  check_speeds(f.velocities, prefix + "velocities");
  return f;
}

void check_rows(const Points& points, std::size_t expected, const std::string& name,
                const std::string& reference) {
  if (points.size() != expected) {
    throw py::value_error(name + ": expected " + std::to_string(expected) + " rows (as " +
                          reference + "), found " + std::to_string(points.size()));
  }
}

py::array_t<double> read_only(const std::vector<double>& values) {
  return read_only(values, values.size(), 1).reshape({static_cast<py::ssize_t>(values.size())});
}

py::array_t<double> read_only(const std::vector<double>& values, std::size_t rows,
                              std::size_t columns) {
  py::array_t<double> array({static_cast<py::ssize_t>(rows), static_cast<py::ssize_t>(columns)});
  std::copy(values.begin(), values.end(), array.mutable_data());
  py::detail::array_proxy(array.ptr())->flags &= ~py::detail::npy_api::NPY_ARRAY_WRITEABLE_;
  return array;
}

py::object to_python(const formats::ParameterValue& value) {
  return std::visit([](const auto& v) -> py::object { return py::cast(v); }, value);
}

py::dict to_python(const formats::Parameters& parameters) {
  py::dict out;
  for (const auto& [key, value] : parameters) out[py::str(key)] = to_python(value);
  return out;
}

py::dict to_python(const formats::ResultTable& table) {
  py::dict columns;
  py::dict units;
  py::dict descriptions;
  for (const formats::ResultColumn& column : table.columns) {
    columns[py::str(column.name)] = read_only(column.values);
    units[py::str(column.name)] = column.unit;
    descriptions[py::str(column.name)] = column.meaning;
  }
  py::dict out;
  out["name"] = table.name;
  out["columns"] = columns;
  out["units"] = units;
  out["descriptions"] = descriptions;
  out["attributes"] = to_python(table.attributes);
  return out;
}

std::string keyword_message(const std::string& message,
                            const std::vector<std::pair<std::string, std::string>>& keywords) {
  for (const auto& [option, keyword] : keywords) {
    if (message.rfind(option, 0) == 0) {
      const std::size_t end = option.size();
      if (end == message.size() || message[end] == ':' || message[end] == ' ') {
        return keyword + message.substr(end);
      }
    }
  }
  return message;
}

std::vector<Eigen::Vector2i> images_from(const py::handle& object, std::size_t rows,
                                         const std::string& name) {
  const py::array array = py::array::ensure(object);
  if (!array || (array.dtype().kind() != 'i' && array.dtype().kind() != 'u')) {
    throw py::type_error(name + ": expected an N x 2 array of integers");
  }
  if (array.ndim() != 2 || static_cast<std::size_t>(array.shape(0)) != rows ||
      (array.shape(1) != 2 && array.shape(1) != 3)) {
    throw py::value_error(name + ": expected " + std::to_string(rows) +
                          " rows of 2 (or 3) image counters");
  }
  const auto counters = array.cast<py::array_t<std::int64_t, py::array::c_style>>();
  const auto view = counters.unchecked<2>();
  std::vector<Eigen::Vector2i> images(rows);
  for (std::size_t i = 0; i < rows; ++i) {
    for (py::ssize_t a = 0; a < 2; ++a) {
      const std::int64_t n = view(static_cast<py::ssize_t>(i), a);
      if (n < INT32_MIN || n > INT32_MAX) {
        throw py::value_error(name + ": expected 32-bit counters, found " + std::to_string(n) +
                              " in row " + std::to_string(i));
      }
      images[i][static_cast<int>(a)] = static_cast<int>(n);
    }
  }
  return images;
}

Eigen::Vector2d displacement_from(const py::handle& object, const std::string& name) {
  const auto array = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(object);
  if (!array || array.ndim() != 1 || (array.shape(0) != 2 && array.shape(0) != 3)) {
    throw py::value_error(name + ": expected [dx, dy] in sigma");
  }
  const Eigen::Vector2d d{array.at(0), array.at(1)};
  if (!d.allFinite()) throw py::value_error(name + ": expected finite components");
  return d;
}

}  // namespace gran::python
