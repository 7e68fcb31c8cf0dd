// write_partial / read_partial: the layout in partial_result.hpp and
// data-schema/results/partial.md.

#include "gran/formats/partial_result.hpp"

#include <sstream>
#include <stdexcept>

#include "gran/formats/error.hpp"
#include "gran/formats/validation.hpp"
#include "hdf5_io.hpp"
#include "layout.hpp"
#include "parameters_io.hpp"
#include "result_files.hpp"

namespace gran::formats {

using detail::Handle;

namespace {

void write_int64s(hid_t loc, const std::string& name, const std::vector<std::int64_t>& values) {
  detail::write_array(loc, name, H5T_STD_I64LE, H5T_NATIVE_INT64, {values.size()}, values.data());
}

void write_file(const std::filesystem::path& temporary, const std::filesystem::path& shown,
                const PartialResult& partial) {
  Handle file = detail::create_file_as(temporary, shown);
  Handle root = detail::create_group(file.get(), "/gran_partial");
  detail::write_string_attribute(root.get(), "kind", partial.kind);
  detail::write_string_attribute(root.get(), "schema_version", schema_version());
  detail::write_string_attribute(root.get(), "creator", detail::creator());
  detail::write_string_array_attribute(root.get(), "command", partial.command);
  Handle provenance = detail::create_group(root.get(), "provenance");
  detail::write_parameters(provenance.get(), partial.provenance);
  for (std::size_t k = 0; k < partial.inputs.size(); ++k) {
    const PartialInput& input = partial.inputs[k];
    Handle group = detail::create_group(file.get(), "/input" + std::to_string(k));
    detail::write_string_attribute(group.get(), "source_file", input.source_file);
    detail::write_int_attribute(group.get(), "source_frames", input.source_frames);
    write_int64s(group.get(), "samples", input.samples);
    write_int64s(group.get(), "series",
                 std::vector<std::int64_t>(input.series.begin(), input.series.end()));
    Handle attributes = detail::create_group(group.get(), "attributes");
    detail::write_parameters(attributes.get(), input.attributes);
    Handle arrays = detail::create_group(group.get(), "arrays", true);
    for (const StateArray& a : input.arrays) {
      const hsize_t rows = a.width > 0 ? a.values.size() / a.width : 0;
      detail::write_array(arrays.get(), a.name, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE,
                          {rows, static_cast<hsize_t>(a.width)}, a.values.data());
    }
  }
  if (!file.reset()) {
    throw FormatError(shown.string(), "/", "expected to close the file, found an HDF5 error");
  }
}

std::vector<std::int64_t> read_index_list(hid_t group, const std::string& name,
                                          const std::string& file) {
  const std::string path = detail::path_of(group) + "/" + name;
  if (detail::kind_of(group, name) != detail::ObjectKind::dataset) {
    throw FormatError(file, path, "expected an int64 dataset, found none");
  }
  Handle dataset = detail::open_dataset(group, name);
  if (detail::shape_of(dataset.get()).size() != 1 ||
      detail::type_class_of(dataset.get()) != H5T_INTEGER) {
    throw FormatError(file, path,
                      "expected a 1-D integer dataset, found " +
                          detail::describe_type(dataset.get()) + " " +
                          detail::describe_shape(detail::shape_of(dataset.get())));
  }
  return detail::read_int64s(dataset.get());
}

PartialInput read_input(hid_t group, const std::string& file) {
  PartialInput input;
  const std::string where = detail::path_of(group);
  input.source_file = detail::read_string_attribute(group, "source_file").value_or("");
  if (input.source_file.empty()) {
    throw FormatError(file, where, "expected the attribute source_file, found none");
  }
  const auto frames = detail::read_int_array_attribute(group, "source_frames");
  if (frames.size() != 1 || frames.front() < 1) {
    throw FormatError(file, where, "expected the attribute source_frames (>= 1), found none");
  }
  input.source_frames = frames.front();
  input.samples = read_index_list(group, "samples", file);
  std::int64_t total = 0;
  for (std::int64_t n : read_index_list(group, "series", file)) {
    if (n < 1)
      throw FormatError(file, where + "/series",
                        "expected lengths >= 1, found " + std::to_string(n));
    input.series.push_back(static_cast<std::size_t>(n));
    total += n;
  }
  if (total != static_cast<std::int64_t>(input.samples.size()) || input.samples.empty()) {
    throw FormatError(file, where + "/series",
                      "expected series adding up to the " + std::to_string(input.samples.size()) +
                          " samples, found " + std::to_string(total));
  }
  for (std::size_t k = 0; k < input.samples.size(); ++k) {
    if (input.samples[k] < 0 || input.samples[k] >= input.source_frames ||
        (k > 0 && input.samples[k] <= input.samples[k - 1])) {
      throw FormatError(file, where + "/samples",
                        "expected increasing frame indices below source_frames " +
                            std::to_string(input.source_frames) + ", found " +
                            std::to_string(input.samples[k]) + " at " + std::to_string(k));
    }
  }
  if (detail::kind_of(group, "attributes") == detail::ObjectKind::group) {
    Handle attributes = detail::open_group(group, "attributes");
    input.attributes = detail::read_parameters(attributes.get());
  }
  if (detail::kind_of(group, "arrays") != detail::ObjectKind::group) {
    throw FormatError(file, where + "/arrays", "expected the state arrays, found none");
  }
  Handle arrays = detail::open_group(group, "arrays");
  for (const std::string& name : detail::children(arrays.get())) {
    Handle dataset = detail::open_dataset(arrays.get(), name);
    const std::vector<hsize_t> shape = detail::shape_of(dataset.get());
    if (shape.size() != 2 || shape[0] != input.samples.size() ||
        detail::type_class_of(dataset.get()) != H5T_FLOAT) {
      throw FormatError(file, where + "/arrays/" + name,
                        "expected float64 [" + std::to_string(input.samples.size()) +
                            "][width], found " + detail::describe_type(dataset.get()) + " " +
                            detail::describe_shape(shape));
    }
    StateArray a{name, static_cast<std::size_t>(shape[1]), {}};
    a.values.resize(static_cast<std::size_t>(shape[0] * shape[1]));
    if (!a.values.empty()) detail::read_all(dataset.get(), H5T_NATIVE_DOUBLE, a.values.data());
    input.arrays.push_back(std::move(a));
  }
  return input;
}

}  // namespace

void write_partial(const std::filesystem::path& path, const PartialResult& partial) {
  if (path.extension() != ".h5") {
    throw std::invalid_argument(path.string() +
                                ": expected a partial result file ending in .h5, found '" +
                                path.extension().string() + "'");
  }
  detail::write_through_temporary(
      path, [&](const std::filesystem::path& temporary) { write_file(temporary, path, partial); });
}

PartialResult read_partial(const std::filesystem::path& path) {
  const std::string file = path.string();
  Handle h5 = detail::open_file(path, false);
  if (detail::kind_of(h5.get(), "/gran_partial") != detail::ObjectKind::group) {
    const bool finished = detail::kind_of(h5.get(), "/gran_result") == detail::ObjectKind::group;
    throw FormatError(file, "/gran_partial",
                      finished ? "expected a partial result (written with --partial), found a "
                                 "finished result file"
                               : "expected a partial result (written with --partial), found none");
  }
  Handle root = detail::open_group(h5.get(), "/gran_partial");
  PartialResult partial;
  partial.kind = detail::read_string_attribute(root.get(), "kind").value_or("");
  const std::string version =
      detail::read_string_attribute(root.get(), "schema_version").value_or("");
  std::istringstream in(version);
  int major = 0;
  char dot = 0;
  int minor = 0;
  if (!(in >> major >> dot >> minor) || dot != '.' || major > layout::schema_major) {
    throw FormatError(file, "/gran_partial",
                      "expected schema_version " + std::to_string(layout::schema_major) +
                          ".x or older, found \"" + version + "\"");
  }
  if (partial.kind.empty())
    throw FormatError(file, "/gran_partial", "expected the attribute kind, found none");
  // Before 1.6 the per-frame sums of currents and of lagged vortex fields did not follow the
  // drifting centre of mass (data-schema/CHANGELOG.md): joining them with newer ones would mix
  // two definitions.
  if ((partial.kind == "currents" || partial.kind == "vortex") && major == 1 && minor < 6) {
    throw FormatError(file, "/gran_partial",
                      "a " + partial.kind + " part of schema " + version +
                          " holds sums that do not follow the centre of mass (changed in 1.6); "
                          "write the part again");
  }
  partial.command = detail::read_string_array_attribute(root.get(), "command");
  if (partial.command.empty()) {
    throw FormatError(file, "/gran_partial", "expected the attribute command, found none");
  }
  if (detail::kind_of(root.get(), "provenance") == detail::ObjectKind::group) {
    Handle provenance = detail::open_group(root.get(), "provenance");
    partial.provenance = detail::read_parameters(provenance.get());
  }
  for (std::size_t k = 0;; ++k) {
    const std::string name = "input" + std::to_string(k);
    if (detail::kind_of(h5.get(), name) != detail::ObjectKind::group) break;
    Handle group = detail::open_group(h5.get(), name);
    partial.inputs.push_back(read_input(group.get(), file));
  }
  if (partial.inputs.empty())
    throw FormatError(file, "/input0", "expected at least one input, found none");
  return partial;
}

}  // namespace gran::formats
