// validate_trajectory: checks a file against data-schema/trajectory.tsv (compiled in) and then
// reads every frame, observable and collision row through TrajectoryReader.
//
// Schema checks apply to files with the gran module (/h5md/modules/gran); a foreign H5MD file
// gets the reader's checks only. Every object of a gran file must be documented in the TSV, so
// the writer and the schema cannot drift apart unnoticed.

#include "gran/formats/validation.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <set>

#include "gran/formats/error.hpp"
#include "gran/formats/trajectory_reader.hpp"
#include "hdf5_io.hpp"
#include "layout.hpp"
#include "schema.hpp"

namespace gran::formats {

using detail::Handle;
using detail::ObjectKind;
using detail::SchemaRow;

namespace {

struct Problems {
  std::vector<ValidationProblem> list;
  void add(const std::string& path, const std::string& message) {
    for (const ValidationProblem& p : list) {
      if (p.hdf5_path == path && p.message == message) return;
    }
    list.push_back({path, message});
  }
  /// A FormatError's message is `file: path: what`; keep path and what.
  void add(const std::string& file, const FormatError& error) {
    std::string what = error.what();
    if (what.rfind(file + ": ", 0) == 0) what = what.substr(file.size() + 2);
    const std::size_t colon = what.find(": ");
    if (!what.empty() && what.front() == '/' && colon != std::string::npos) {
      add(what.substr(0, colon), what.substr(colon + 2));
    } else {
      add("/", what);
    }
  }
};

// --- what the file holds ---------------------------------------------------------------------

struct Entry {
  std::string kind;  ///< group | dataset | attribute | other
};

/// Adds every link below `group_path` to `entries` (path -> "group", "dataset", or "other" for
/// soft and external links and other objects), each group once. `complete` turns false if a group
/// cannot be listed (detail::children refuses damaged groups before HDF5 lists them).
void list_links(hid_t file, const std::string& group_path, std::map<std::string, Entry>& entries,
                std::set<haddr_t>& seen, bool& complete) {
  std::vector<std::string> names;
  Handle group;
  try {
    group = detail::open_group(file, group_path);
    names = detail::children(group.get());
  } catch (const FormatError&) {
    complete = false;
    return;
  }
  for (const std::string& name : names) {
    const std::string path = detail::join(group_path, name);
    H5L_info_t link;
    if (H5Lget_info(group.get(), name.c_str(), &link, H5P_DEFAULT) < 0) {
      complete = false;
      continue;
    }
    const ObjectKind kind =
        link.type == H5L_TYPE_HARD ? detail::kind_of(file, path) : ObjectKind::other;
    entries[path] = {kind == ObjectKind::group     ? "group"
                     : kind == ObjectKind::dataset ? "dataset"
                                                   : "other"};
    if (kind != ObjectKind::group) continue;
    const auto group_info = detail::object_info(file, path);  // listed once, however reached
    if (group_info && seen.insert(group_info->address).second) {
      list_links(file, path, entries, seen, complete);
    }
  }
}

std::string attribute_name(hid_t attr) {
  const ssize_t size = H5Aget_name(attr, 0, nullptr);
  std::string name(static_cast<std::size_t>(std::max<ssize_t>(size, 0)) + 1, '\0');
  H5Aget_name(attr, name.size(), name.data());
  name.resize(static_cast<std::size_t>(std::max<ssize_t>(size, 0)));
  return name;
}

/// Every link and attribute in the file. `complete` is false when HDF5 stopped part way (a
/// damaged group): what follows the damage is then missing from the list.
std::map<std::string, Entry> list_file(hid_t file, bool& complete) {
  std::map<std::string, Entry> entries;
  std::set<haddr_t> seen;
  complete = true;
  list_links(file, "/", entries, seen, complete);
  std::map<std::string, Entry> attributes;
  entries["/"] = {"group"};
  for (const auto& [path, entry] : entries) {
    if (entry.kind == "other") continue;
    // Attributes by the object's path, without opening it: opening a dataset decodes its
    // layout, which for a virtual dataset HDF5 must not do before open_dataset's check.
    const auto info = detail::object_info(file, path);
    if (!info) continue;
    for (hsize_t k = 0; k < info->attributes; ++k) {
      Handle attr = detail::attribute_handle(H5Aopen_by_idx(
          file, path.c_str(), H5_INDEX_NAME, H5_ITER_INC, k, H5P_DEFAULT, H5P_DEFAULT));
      if (attr)
        attributes[(path == "/" ? "" : path) + "@" + attribute_name(attr.get())] = {"attribute"};
    }
  }
  entries.erase("/");
  entries.merge(attributes);
  return entries;
}

// --- matching schema rows --------------------------------------------------------------------

std::vector<std::string> components(const std::string& path) {
  std::vector<std::string> parts;
  std::size_t start = 0;
  while (start < path.size()) {
    std::size_t end = path.find_first_of("/@", start + 1);
    if (end == std::string::npos) end = path.size();
    parts.push_back(path.substr(start, end - start));
    start = end;
  }
  return parts;
}

bool is_placeholder(const std::string& part) {
  const std::size_t at = part.front() == '/' || part.front() == '@' ? 1 : 0;
  return part.size() > at + 1 && part[at] == '{' && part.back() == '}';
}

/// `{x}` matches one path component; with `free_form`, a `{x}` last component matches any depth
/// below (the free-form /parameters tree); `{object}@attr` matches the attribute on any object.
bool matches(const std::string& pattern, const std::string& path, bool free_form) {
  if (pattern.rfind("{object}@", 0) == 0) {
    const std::size_t at = path.rfind('@');
    return at != std::string::npos && path.substr(at) == pattern.substr(8);
  }
  const std::vector<std::string> p = components(pattern);
  const std::vector<std::string> q = components(path);
  for (std::size_t k = 0; k < p.size(); ++k) {
    if (k >= q.size()) return false;
    if (is_placeholder(p[k])) {
      if (p[k].front() != q[k].front()) return false;  // '/' vs '@'
      if (free_form && k + 1 == p.size() && p[k].front() == '/') {
        return std::none_of(q.begin() + static_cast<std::ptrdiff_t>(k), q.end(),
                            [](const std::string& c) { return c.front() == '@'; });
      }
      continue;
    }
    if (p[k] != q[k]) return false;
  }
  return p.size() == q.size();
}

// --- checking one object ---------------------------------------------------------------------

std::string describe_attribute_type(hid_t attr) {
  Handle type = detail::type_handle(H5Aget_type(attr));
  return detail::describe_datatype(type.get());
}

std::vector<hsize_t> attribute_shape(hid_t attr) {
  Handle space = detail::space_handle(H5Aget_space(attr));
  const int rank = H5Sget_simple_extent_ndims(space.get());
  std::vector<hsize_t> dims(static_cast<std::size_t>(std::max(rank, 0)));
  if (rank > 0) H5Sget_simple_extent_dims(space.get(), dims.data(), nullptr);
  return dims;
}

class Checker {
 public:
  Checker(hid_t file, Problems& problems) : file_(file), problems_(problems) {}

  void check(const SchemaRow& row, const std::string& path, const std::string& kind,
             bool free_form_group) {
    if (kind != row.type) {
      if (free_form_group && kind == "group") return;
      problems_.add(path, "expected a " + row.type + ", found a " + kind);
      return;
    }
    if (row.type == "group") return;
    std::string dtype;
    std::vector<hsize_t> shape;
    if (row.type == "dataset") {
      Handle d = detail::open_dataset(file_, path);
      dtype = detail::describe_type(d.get());
      shape = detail::shape_of(d.get());
      check_unit(row, path, d.get());
      if (row.path == "/observables/{name}/value") {
        for (const char* attr : {"gran_unit", "description"}) {
          if (!detail::has_attribute(d.get(), attr)) {
            problems_.add(path, std::string("expected attribute ") + attr + ", found none");
          }
        }
      }
      check_hard_link(row, path);
    } else {
      const std::size_t at = path.rfind('@');
      const std::string object = at == 0 ? "/" : path.substr(0, at);
      Handle attr = detail::attribute_handle(H5Aopen_by_name(
          file_, object.c_str(), path.substr(at + 1).c_str(), H5P_DEFAULT, H5P_DEFAULT));
      if (!attr) return;
      dtype = describe_attribute_type(attr.get());
      shape = attribute_shape(attr.get());
    }
    if (row.dtype != "any" && dtype != row.dtype) {
      problems_.add(path, "expected dtype " + row.dtype + ", found " + dtype);
    }
    check_shape(row, path, shape);
  }

 private:
  void check_unit(const SchemaRow& row, const std::string& path, hid_t dataset) {
    if (row.unit == "-" || !detail::has_attribute(dataset, "gran_unit")) return;
    const std::string unit = detail::read_string_attribute(dataset, "gran_unit").value_or("");
    if (unit != row.unit) {
      problems_.add(path + "@gran_unit", "expected \"" + row.unit + "\", found \"" + unit + "\"");
    }
  }

  void check_hard_link(const SchemaRow& row, const std::string& path) {
    static constexpr std::string_view prefix = "hard link to ";
    if (row.meaning.rfind(prefix, 0) != 0) return;
    const std::string target = row.meaning.substr(prefix.size());
    const auto a = detail::object_info(file_, path);
    const auto b = detail::object_info(file_, target);
    if (!a || !b || a->address != b->address) {
      problems_.add(path, "expected a hard link to " + target + ", found a separate object");
    }
  }

  void check_shape(const SchemaRow& row, const std::string& path,
                   const std::vector<hsize_t>& shape) {
    if (row.shape == "-") return;
    if (row.shape == "scalar") {
      if (!shape.empty() && !(shape.size() == 1 && shape[0] == 1)) {
        problems_.add(path, "expected a scalar, found shape " + detail::describe_shape(shape));
      }
      return;
    }
    std::vector<std::string> dims;
    for (std::size_t k = 0; k < row.shape.size(); ++k) {
      if (row.shape[k] == '[')
        dims.push_back(row.shape.substr(k + 1, row.shape.find(']', k) - k - 1));
    }
    if (dims.size() != shape.size()) {
      problems_.add(path,
                    "expected shape " + row.shape + ", found " + detail::describe_shape(shape));
      return;
    }
    for (std::size_t k = 0; k < dims.size(); ++k) {
      const std::string& d = dims[k];
      if (std::all_of(d.begin(), d.end(), [](char c) { return c >= '0' && c <= '9'; })) {
        if (std::stoull(d) != shape[k]) {
          problems_.add(path,
                        "expected shape " + row.shape + ", found " + detail::describe_shape(shape));
          return;
        }
        continue;
      }
      if (d == "F" || d == "C") {
        extents_[d].emplace_back(shape[k], path);
        continue;
      }
      const auto [it, inserted] = bound_.try_emplace(d, shape[k], path);
      if (!inserted && it->second.first != shape[k]) {
        problems_.add(path, "expected " + d + " = " + std::to_string(it->second.first) +
                                " (as in " + it->second.second + "), found " +
                                std::to_string(shape[k]));
      }
    }
  }

 public:
  /// The frame and collision counts. A writer killed in the middle of a frame leaves some
  /// per-frame series one row longer than the others (data-schema/on-disk.md), never more; the
  /// collision columns may differ by the rows of that frame (checked against the frame times
  /// by check_content).
  void check_extents() {
    const auto it = extents_.find("F");
    if (it == extents_.end()) return;
    hsize_t frames = ~hsize_t{0};
    std::string shortest;
    for (const auto& [size, path] : it->second) {
      if (size < frames) frames = size, shortest = path;
    }
    for (const auto& [size, path] : it->second) {
      if (size > frames + 1) {
        problems_.add(path, "expected F = " + std::to_string(frames) + " (as in " + shortest +
                                ") or one more (a frame a killed writer left unfinished), found " +
                                std::to_string(size));
      }
    }
  }

 private:
  hid_t file_;
  Problems& problems_;
  std::map<std::string, std::pair<hsize_t, std::string>> bound_;  ///< N, W, ... -> size, where
  std::map<std::string, std::vector<std::pair<hsize_t, std::string>>> extents_;  ///< F, C
};

/// A dataset row ending in `{key}` stands for a free-form tree of scalar datasets and groups.
bool free_form_row(const SchemaRow& row) {
  return row.type == "dataset" && row.path.back() == '}';
}

void check_schema(hid_t file, Problems& problems) {
  bool complete = true;
  const std::map<std::string, Entry> entries = list_file(file, complete);
  if (!complete) {
    problems.add("/",
                 "expected every group's links to be listable, found a group HDF5 cannot "
                 "list past a damaged link (the objects after it are not checked)");
  }
  const std::vector<SchemaRow>& rows = detail::trajectory_schema();
  Checker checker(file, problems);
  for (const SchemaRow& row : rows) {
    const bool pattern = row.path.find('{') != std::string::npos;
    if (!pattern) {
      const auto it = entries.find(row.path);
      if (it == entries.end()) {
        if (row.required) problems.add(row.path, "expected a " + row.type + ", found nothing");
        continue;
      }
      checker.check(row, row.path, it->second.kind, false);
      continue;
    }
    const bool free_form = free_form_row(row);
    for (const auto& [path, entry] : entries) {
      if (matches(row.path, path, free_form)) checker.check(row, path, entry.kind, free_form);
    }
  }
  checker.check_extents();
  for (const auto& [listed, entry] : entries) {
    const std::string& path = listed;  // a binding Clang before 16 cannot capture
    const bool documented = std::any_of(rows.begin(), rows.end(), [&](const SchemaRow& row) {
      return row.path == path || matches(row.path, path, free_form_row(row));
    });
    if (!documented) {
      problems.add(path,
                   "expected only objects documented in data-schema/trajectory.tsv, found "
                   "an undocumented " +
                       entry.kind);
    }
  }
}

// --- checking the content through the reader ---------------------------------------------------

/// The collision columns may be longer than the reader's row count only by rows of the frame a
/// killed writer left unfinished, logged after the last complete frame: a column that ends
/// before a row of a complete frame has lost that row.
void check_collision_lengths(const std::filesystem::path& path, const TrajectoryReader& reader,
                             Problems& problems) {
  const TrajectoryInfo& info = reader.info();
  if (!reader.has_collision_log() || reader.frame_count() == 0) return;
  const std::string file = path.string();
  const Handle f = detail::open_file(path, false);
  const std::string table = std::string(layout::collisions);
  const Handle time =
      detail::open_dataset(f.get(), table + "/" + std::string(layout::collision_time));
  const hsize_t rows = detail::shape_of(time.get()).at(0);
  if (rows <= info.collision_count) return;
  double next = 0.0;
  detail::read_rows(time.get(), H5T_NATIVE_DOUBLE, info.collision_count, 1, &next);
  if (!(next > info.last_time)) {
    problems.add(table,
                 "expected every column to hold the rows up to the last complete frame "
                 "(time " +
                     std::to_string(info.last_time) +
                     "), found a column that ends "
                     "at row " +
                     std::to_string(info.collision_count) + " before a row at time " +
                     std::to_string(next));
  }
}

void check_content(const std::filesystem::path& path, const ProgressOptions& progress,
                   Problems& problems) {
  const std::string file = path.string();
  try {
    const TrajectoryReader reader(path);
    const TrajectoryInfo& info = reader.info();
    ProgressMeter meter(progress, file + ": ");
    std::size_t bad_frames = 0;
    for (std::size_t k = 0; k < reader.frame_count(); ++k) {
      try {
        (void)reader.read_frame(k);
      } catch (const FormatError& e) {
        if (++bad_frames <= 10) problems.add(file, e);
      }
      if (meter.due()) {
        meter.show(count_progress("frame", k + 1, reader.frame_count(), meter.elapsed_seconds()));
      }
    }
    if (bad_frames > 10) {
      problems.add(info.particles_group, "expected readable finite frames, found " +
                                             std::to_string(bad_frames) + " bad frames in all");
    }
    for (const std::string& name : reader.observable_names()) {
      const std::string where = std::string(layout::observables) + "/" + name + "/value";
      try {
        const std::vector<double> values = reader.observable(name);
        const auto bad =
            std::find_if(values.begin(), values.end(), [](double v) { return !std::isfinite(v); });
        if (bad != values.end()) {
          problems.add(where, "expected finite values, found " + std::to_string(*bad) +
                                  " at frame " + std::to_string(bad - values.begin()));
        }
      } catch (const FormatError& e) {
        problems.add(file, e);
      }
    }
    // Every row through the reader, which checks each row (and each frame's rows against its
    // checksum) and refuses the first bad one.
    constexpr std::size_t block = 100000;
    for (std::size_t first = 0; first < info.collision_count; first += block) {
      try {
        (void)reader.read_collisions(first, first + block);
      } catch (const FormatError& e) {
        problems.add(file, e);
        break;
      }
      if (meter.due()) {
        meter.show(count_progress("collision", std::min(first + block, info.collision_count),
                                  info.collision_count, meter.elapsed_seconds()));
      }
    }
    check_collision_lengths(path, reader, problems);
  } catch (const FormatError& e) {
    problems.add(file, e);
  }
}

}  // namespace

std::vector<ValidationProblem> validate_trajectory(const std::filesystem::path& path,
                                                   const ProgressOptions& progress) {
  Problems problems;
  try {
    const Handle file = detail::open_file(path, false);
    if (detail::exists(file.get(), std::string(layout::module_group))) {
      check_schema(file.get(), problems);
    }
  } catch (const FormatError& e) {
    problems.add(path.string(), e);
    return problems.list;
  }
  check_content(path, progress, problems);
  return problems.list;
}

}  // namespace gran::formats
