// TrajectoryWriter, part 1: creating the fixed layout of a new file (the groups, the extendible
// datasets, the MDAnalysis view, /observables, /events, /parameters). The tree is in
// data-schema/README.md.

#include "trajectory_writer_layout.hpp"

#include <algorithm>
#include <string>

#include "gran/formats/version.hpp"
#include "hdf5_io.hpp"
#include "layout.hpp"
#include "ordered_write_driver.hpp"

namespace gran::formats::writer_layout {

using detail::Handle;

namespace {
std::string str(std::string_view s) {
  return std::string(s);
}
}  // namespace

std::string element(std::string_view name) {
  return str(layout::primary) + "/" + str(name);
}

static hsize_t particle_chunk(std::size_t n) {
  return std::max<hsize_t>(1, std::min<hsize_t>(n, layout::max_particles_per_chunk));
}

/// Hard-links the primary step/time into the time-dependent element group `group`.
static void link_step_time(hid_t file, const std::string& group) {
  for (const char* name : {"step", "time"}) {
    const std::string source = element("position") + "/" + name;
    const std::string target = group + "/" + name;
    if (H5Lcreate_hard(file, source.c_str(), file, target.c_str(), H5P_DEFAULT, H5P_DEFAULT) < 0) {
      detail::fail(file, target, "expected to create a hard link, found that HDF5 refused it");
    }
  }
}

void write_h5md_metadata(hid_t file, const TrajectoryHeader& header) {
  Handle h5md = detail::create_group(file, "/h5md");
  detail::write_int_array_attribute(h5md.get(), "version", {1, 1});
  Handle author = detail::create_group(h5md.get(), "author");
  detail::write_string_attribute(author.get(), "name", header.author_name);
  Handle creator = detail::create_group(h5md.get(), "creator");
  detail::write_string_attribute(creator.get(), "name", header.creator_name);
  detail::write_string_attribute(creator.get(), "version",
                                 header.creator_version.empty()
                                     ? std::string(software_version) + " (" + git_commit + ")"
                                     : header.creator_version);
  Handle module = detail::create_group(file, str(layout::module_group));
  detail::write_int_array_attribute(module.get(), "version",
                                    {layout::schema_major, layout::schema_minor});
  detail::write_string_attribute(module.get(), "software_version",
                                 std::string(software_version) + " (" + git_commit + ")");
}

void write_box_group(hid_t parent, int dimension) {
  Handle box = detail::create_group(parent, "box");
  detail::write_int_attribute(box.get(), "dimension", dimension);
  detail::write_string_array_attribute(
      box.get(), "boundary",
      std::vector<std::string>(static_cast<std::size_t>(dimension), "periodic"));
}

/// The primary 2D group /particles/disks. Returns nothing; handles are reopened by the caller.
void create_primary(hid_t file, const TrajectoryHeader& header) {
  const std::size_t n = header.particle_count;
  const hsize_t hn = n;
  Handle group = detail::create_group(file, str(layout::primary));
  write_box_group(group.get(), 2);

  const detail::SeriesLayout small{H5T_STD_I64LE, {}, layout::series_chunk_rows, {}, false};
  // step's and position's object headers in one page (with time's between them), whose
  // rewrite the ordered-write driver makes one write: a frame's extents grow together.
  detail::ordered_write_start_page(detail::file_name_of(file));
  Handle step = detail::create_series(file, element("position/step"), small);
  Handle time = detail::create_series(file, element("position/time"),
                                      {H5T_IEEE_F64LE, {}, layout::series_chunk_rows, {}, false});
  detail::write_string_attribute(time.get(), "gran_unit", "sigma/v0");

  const detail::SeriesLayout vectors{H5T_IEEE_F64LE, {hn, 2}, 1, {particle_chunk(n), 2}, true};
  Handle position = detail::create_series(file, element("position/value"), vectors);
  detail::write_string_attribute(position.get(), "gran_unit", "sigma");
  Handle velocity = detail::create_series(file, element("velocity/value"), vectors);
  detail::write_string_attribute(velocity.get(), "gran_unit", "v0");
  Handle image = detail::create_series(file, element("image/value"),
                                       {H5T_STD_I32LE, {hn, 2}, 1, {particle_chunk(n), 2}, true});
  detail::write_string_attribute(image.get(), "gran_unit", "1");
  if (!header.image_counters_known) detail::write_int_attribute(image.get(), "gran_unknown", 1);
  Handle edges =
      detail::create_series(file, element("box/edges/value"),
                            {H5T_IEEE_F64LE, {2}, layout::series_chunk_rows, {2}, false});
  detail::write_string_attribute(edges.get(), "gran_unit", "sigma");
  for (const char* name : {"velocity", "image", "box/edges"}) {
    link_step_time(file, element(name));
  }

  const std::vector<double> mass(n, header.mass);
  const std::vector<double> diameter(n, header.diameter);
  const std::vector<double> radius(n, header.diameter / 2.0);
  const std::vector<std::int32_t> species(n, 0);
  detail::write_array(file, element("mass"), H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, {hn}, mass.data());
  detail::write_array(file, element("diameter"), H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, {hn},
                      diameter.data());
  detail::write_array(file, element("radius"), H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, {hn},
                      radius.data());
  detail::write_array(file, element("species"), H5T_STD_I32LE, H5T_NATIVE_INT32, {hn},
                      species.data());
  for (const char* name : {"mass", "diameter", "radius"}) {
    Handle d = detail::open_dataset(file, element(name));
    detail::write_string_attribute(d.get(), "gran_unit",
                                   name == std::string("mass") ? "m" : "sigma");
  }
}

/// Creates the float64 virtual dataset `target` (intermediate groups too) whose mappings are
/// already set in `dcpl`.
static void create_virtual_dataset(hid_t file, const std::string& target, hid_t space, hid_t dcpl) {
  Handle lcpl = detail::plist_handle(H5Pcreate(H5P_LINK_CREATE));
  H5Pset_create_intermediate_group(lcpl.get(), 1);
  Handle dataset = detail::dataset_handle(
      H5Dcreate2(file, target.c_str(), H5T_IEEE_F64LE, space, lcpl.get(), dcpl, H5P_DEFAULT));
  if (!dataset) detail::fail(file, target, "expected to create a virtual dataset, found refusal");
}

/// A 3D virtual dataset [F][n][3] over a 2D source [F][n][2]; z stays at the fill value 0.
static void create_vector_view(hid_t file, const std::string& target, const std::string& source,
                               hsize_t n) {
  const hsize_t dims[3] = {0, n, 3};
  const hsize_t max_dims[3] = {H5S_UNLIMITED, n, 3};
  Handle space = detail::space_handle(H5Screate_simple(3, dims, max_dims));
  Handle dcpl = detail::plist_handle(H5Pcreate(H5P_DATASET_CREATE));
  const double zero = 0.0;
  H5Pset_fill_value(dcpl.get(), H5T_NATIVE_DOUBLE, &zero);
  const hsize_t src_dims[3] = {0, n, 2};
  const hsize_t src_max[3] = {H5S_UNLIMITED, n, 2};
  for (hsize_t c = 0; c < 2; ++c) {
    Handle vspace = detail::space_handle(H5Screate_simple(3, dims, max_dims));
    const hsize_t start[3] = {0, 0, c};
    const hsize_t stride[3] = {1, 1, 1};
    const hsize_t count[3] = {H5S_UNLIMITED, 1, 1};
    const hsize_t block[3] = {1, n, 1};
    H5Sselect_hyperslab(vspace.get(), H5S_SELECT_SET, start, stride, count, block);
    Handle sspace = detail::space_handle(H5Screate_simple(3, src_dims, src_max));
    H5Sselect_hyperslab(sspace.get(), H5S_SELECT_SET, start, stride, count, block);
    H5Pset_virtual(dcpl.get(), vspace.get(), ".", source.c_str(), sspace.get());
  }
  create_virtual_dataset(file, target, space.get(), dcpl.get());
}

/// [F][3][3] = diag(Lx, Ly, Lx) over the primary edges [F][2]. Lz only has to be positive for
/// MDAnalysis' minimum image (all z are 0); Lx keeps it in the same units without extra storage.
static void create_box_view(hid_t file, const std::string& target, const std::string& source) {
  const hsize_t dims[3] = {0, 3, 3};
  const hsize_t max_dims[3] = {H5S_UNLIMITED, 3, 3};
  Handle space = detail::space_handle(H5Screate_simple(3, dims, max_dims));
  Handle dcpl = detail::plist_handle(H5Pcreate(H5P_DATASET_CREATE));
  const double zero = 0.0;
  H5Pset_fill_value(dcpl.get(), H5T_NATIVE_DOUBLE, &zero);
  const hsize_t src_dims[2] = {0, 2};
  const hsize_t src_max[2] = {H5S_UNLIMITED, 2};
  const std::pair<hsize_t, hsize_t> mappings[3] = {{0, 0}, {1, 1}, {0, 2}};
  for (const auto& [column, diagonal] : mappings) {
    Handle vspace = detail::space_handle(H5Screate_simple(3, dims, max_dims));
    const hsize_t vstart[3] = {0, diagonal, diagonal};
    const hsize_t vcount[3] = {H5S_UNLIMITED, 1, 1};
    const hsize_t vone[3] = {1, 1, 1};
    H5Sselect_hyperslab(vspace.get(), H5S_SELECT_SET, vstart, vone, vcount, vone);
    Handle sspace = detail::space_handle(H5Screate_simple(2, src_dims, src_max));
    const hsize_t sstart[2] = {0, column};
    const hsize_t scount[2] = {H5S_UNLIMITED, 1};
    const hsize_t sone[2] = {1, 1};
    H5Sselect_hyperslab(sspace.get(), H5S_SELECT_SET, sstart, sone, scount, sone);
    H5Pset_virtual(dcpl.get(), vspace.get(), ".", source.c_str(), sspace.get());
  }
  create_virtual_dataset(file, target, space.get(), dcpl.get());
}

/// Fills /particles/trajectory (created, with its box attributes, before the primary group): the
/// 3D view MDAnalysis reads. MDAnalysis opens the first group h5py lists; /particles tracks
/// creation order, so that is this one.
void create_view(hid_t file, std::size_t n) {
  const std::string view = str(layout::view);
  create_vector_view(file, view + "/position/value", element("position/value"), n);
  create_vector_view(file, view + "/velocity/value", element("velocity/value"), n);
  create_box_view(file, view + "/box/edges/value", element("box/edges/value"));
  for (const char* name : {"position", "velocity", "box/edges"}) {
    link_step_time(file, view + "/" + name);
  }
}

std::vector<std::string> restore_view(hid_t file, std::size_t n) {
  const std::string view = str(layout::view);
  std::vector<std::string> rebuilt;
  const auto restore = [&](const std::string& target, const auto& create) {
    if (detail::exists(file, target)) {
      Handle dataset = detail::open_dataset(file, target);
      Handle dcpl = detail::plist_handle(H5Dget_create_plist(dataset.get()));
      if (dcpl && H5Pget_layout(dcpl.get()) == H5D_VIRTUAL) return;
      dataset.reset();
      if (H5Ldelete(file, target.c_str(), H5P_DEFAULT) < 0) {
        detail::fail(file, target, "expected to replace a plain copy of the view, found refusal");
      }
    }
    create();
    rebuilt.push_back(target);
  };
  const auto hn = static_cast<hsize_t>(n);
  restore(view + "/position/value", [&] {
    create_vector_view(file, view + "/position/value", element("position/value"), hn);
  });
  restore(view + "/velocity/value", [&] {
    create_vector_view(file, view + "/velocity/value", element("velocity/value"), hn);
  });
  restore(view + "/box/edges/value",
          [&] { create_box_view(file, view + "/box/edges/value", element("box/edges/value")); });
  return rebuilt;
}

void create_observables(hid_t file, const std::vector<ObservableDeclaration>& declarations) {
  Handle root = detail::create_group(file, str(layout::observables), true);
  for (const ObservableDeclaration& d : declarations) {
    if (d.name.empty() || d.name.find('/') != std::string::npos) {
      detail::fail(file, str(layout::observables),
                   "expected an observable name without '/', found '" + d.name + "'");
    }
    const std::string group = str(layout::observables) + "/" + d.name;
    if (detail::exists(file, group)) {
      detail::fail(file, group, "expected each observable declared once, found a duplicate");
    }
    Handle value = detail::create_series(
        file, group + "/value", {H5T_IEEE_F64LE, {}, layout::series_chunk_rows, {}, false});
    detail::write_string_attribute(value.get(), "gran_unit", d.unit);
    detail::write_string_attribute(value.get(), "description", d.meaning);
    link_step_time(file, group);
  }
}

void create_collision_table(hid_t file) {
  const std::string table = str(layout::collisions);
  Handle group = detail::create_group(file, table);
  detail::write_string_attribute(
      group.get(), "description",
      "one row per logged binary collision; parallel columns of equal length");
  const detail::SeriesLayout column{H5T_IEEE_F64LE, {}, layout::collision_chunk_rows, {}, false};
  const std::pair<std::string_view, const char*> columns[] = {
      {layout::collision_time, "sigma/v0"},
      {layout::collision_approach_speed, "v0"},
      {layout::collision_relative_speed, "v0"},
      {layout::collision_restitution, "1"},
      {layout::collision_impulse, "m v0"}};
  for (const auto& [name, unit] : columns) {
    Handle d = detail::create_series(file, table + "/" + str(name), column);
    detail::write_string_attribute(d.get(), "gran_unit", unit);
  }
  Handle pair =
      detail::create_series(file, table + "/" + str(layout::collision_pair),
                            {H5T_STD_I32LE, {2}, layout::collision_chunk_rows, {2}, false});
  detail::write_string_attribute(pair.get(), "gran_unit", "1");
}

}  // namespace gran::formats::writer_layout
