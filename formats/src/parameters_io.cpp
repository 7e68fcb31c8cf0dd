#include "parameters_io.hpp"

#include <type_traits>
#include <variant>
#include <vector>

#include "hdf5_io.hpp"

namespace gran::formats::detail {

// Loops over pairs, not structured bindings: Clang before 16 cannot capture a binding.
void write_parameters(hid_t group, const Parameters& parameters) {
  for (const auto& entry : parameters) {
    const std::string& key = entry.first;
    std::visit(
        [&](const auto& v) {
          using T = std::decay_t<decltype(v)>;
          if constexpr (std::is_same_v<T, std::int64_t>) {
            write_array(group, key, H5T_STD_I64LE, H5T_NATIVE_INT64, {}, &v);
          } else if constexpr (std::is_same_v<T, double>) {
            write_array(group, key, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, {}, &v);
          } else {
            write_string_dataset(group, key, v);
          }
        },
        entry.second);
  }
}

void write_parameter_attributes(hid_t object, const Parameters& parameters) {
  for (const auto& entry : parameters) {
    const std::string& key = entry.first;
    std::visit(
        [&](const auto& v) {
          using T = std::decay_t<decltype(v)>;
          if constexpr (std::is_same_v<T, std::int64_t>) {
            write_int_attribute(object, key, v);
          } else if constexpr (std::is_same_v<T, double>) {
            write_double_attribute(object, key, v);
          } else {
            write_string_attribute(object, key, v);
          }
        },
        entry.second);
  }
}

namespace {

// Converts one scalar value (dataset or attribute) of `type` read through `read` and stores it
// as out[key]; anything else (arrays, compound types) is skipped. A scalar HDF5 cannot read is
// damage, and refused: a run record that silently lost its seed or bath would be grouped or
// resumed as another run. Writing into the map directly (rather than returning
// std::optional<ParameterValue>) also avoids a GCC 12 false -Wmaybe-uninitialized under the
// sanitizers. `check_string()` runs before a variable-length string is read (heap_guards.cpp).
template <typename ReadFn, typename CheckFn>
void store_scalar(hid_t owner, const std::string& relative, hid_t type, hssize_t count,
                  ReadFn read_value, CheckFn check_string, Parameters& out,
                  const std::string& key) {
  if (count != 1) return;
  const auto read = [&](hid_t memtype, void* buffer) {
    if (!read_value(memtype, buffer)) {
      fail(owner, relative, "expected a readable value, found one HDF5 cannot read (damaged)");
    }
  };
  switch (H5Tget_class(type)) {
    case H5T_INTEGER: {
      std::int64_t v = 0;
      read(H5T_NATIVE_INT64, &v);
      out[key] = v;
      return;
    }
    case H5T_FLOAT: {
      double v = 0.0;
      read(H5T_NATIVE_DOUBLE, &v);
      out[key] = v;
      return;
    }
    case H5T_STRING: {
      Handle memtype = type_handle(H5Tcopy(H5T_C_S1));
      H5Tset_cset(memtype.get(), H5Tget_cset(type));
      if (H5Tis_variable_str(type) > 0) {
        H5Tset_size(memtype.get(), H5T_VARIABLE);
        check_string();
        char* s = nullptr;
        read(memtype.get(), &s);
        std::string text = s != nullptr ? s : "";
        H5free_memory(s);
        out[key] = text;
        return;
      }
      const std::size_t size = H5Tget_size(type);
      // A damaged type can claim a string of gigabytes: refused before allocating.
      if (size > (std::size_t{1} << 24)) {
        fail(owner, relative,
             "expected a string of at most 16 MiB, found a type of " + std::to_string(size) +
                 " bytes (damaged)");
      }
      H5Tset_size(memtype.get(), size);
      std::vector<char> buffer(size + 1, '\0');
      read(memtype.get(), buffer.data());
      std::string text(buffer.data());
      while (!text.empty() && text.back() == ' ') text.pop_back();
      out[key] = text;
      return;
    }
    default:
      return;
  }
}

void read_attributes(hid_t object, const std::string& prefix, Parameters& out) {
  const auto info = object_info(object);
  if (!info) return;
  for (hsize_t k = 0; k < info->attributes; ++k) {
    Handle attr = attribute_handle(
        H5Aopen_by_idx(object, ".", H5_INDEX_NAME, H5_ITER_INC, k, H5P_DEFAULT, H5P_DEFAULT));
    if (!attr) continue;
    const ssize_t size = H5Aget_name(attr.get(), 0, nullptr);
    std::string name(static_cast<std::size_t>(std::max<ssize_t>(size, 0)) + 1, '\0');
    H5Aget_name(attr.get(), name.size(), name.data());
    name.resize(static_cast<std::size_t>(std::max<ssize_t>(size, 0)));
    Handle type = type_handle(H5Aget_type(attr.get()));
    Handle space = space_handle(H5Aget_space(attr.get()));
    store_scalar(
        object, "@" + name, type.get(), H5Sget_simple_extent_npoints(space.get()),
        [&](hid_t memtype, void* buffer) { return H5Aread(attr.get(), memtype, buffer) >= 0; },
        [&] { require_safe_string_attribute(object, name, 1); }, out, prefix + name);
  }
}

void read_group(hid_t group, const std::string& prefix, Parameters& out) {
  read_attributes(group, prefix, out);
  for (const std::string& name : children(group)) {
    switch (kind_of(group, name)) {
      case ObjectKind::group: {
        Handle sub = open_group(group, name);
        read_group(sub.get(), prefix + name + "/", out);
        break;
      }
      case ObjectKind::dataset: {
        Handle dataset = open_dataset(group, name);
        Handle type = type_handle(H5Dget_type(dataset.get()));
        Handle space = space_handle(H5Dget_space(dataset.get()));
        store_scalar(
            dataset.get(), "", type.get(), H5Sget_simple_extent_npoints(space.get()),
            [&](hid_t memtype, void* buffer) {
              return H5Dread(dataset.get(), memtype, H5S_ALL, H5S_ALL, H5P_DEFAULT, buffer) >= 0;
            },
            [&] { require_safe_string_dataset(dataset.get(), 1); }, out, prefix + name);
        break;
      }
      default:
        break;
    }
  }
}

}  // namespace

Parameters read_parameters(hid_t group) {
  Parameters out;
  read_group(group, "", out);
  return out;
}

}  // namespace gran::formats::detail
