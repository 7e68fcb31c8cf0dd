// Private to gran::formats: reading and writing HDF5 attributes (declared in hdf5_io.hpp).

#include <algorithm>

#include "hdf5_io.hpp"

namespace gran::formats::detail {

bool has_attribute(hid_t object, const std::string& name) {
  return H5Aexists(object, name.c_str()) > 0;
}

H5T_class_t attribute_class(hid_t object, const std::string& name) {
  if (!has_attribute(object, name)) return H5T_NO_CLASS;
  Handle attr = attribute_handle(H5Aopen(object, name.c_str(), H5P_DEFAULT));
  Handle type = type_handle(H5Aget_type(attr.get()));
  return H5Tget_class(type.get());
}

void require_attribute_fits(hid_t object, const std::string& name, std::size_t count,
                            std::size_t element_size) {
  // Attribute data is stored uncompressed inside the file: a damaged dataspace or type that
  // claims more is refused before a buffer is allocated for it.
  hsize_t file_size = 0;
  Handle file = file_handle(H5Iget_file_id(object));
  if (!file || H5Fget_filesize(file.get(), &file_size) < 0) return;
  const long double bytes = static_cast<long double>(count) *
                            static_cast<long double>(std::max<std::size_t>(element_size, 1));
  if (bytes > static_cast<long double>(file_size) + 65536.0L) {
    fail(object, "@" + name,
         "expected an attribute this " + std::to_string(file_size) + "-byte file can hold, found " +
             std::to_string(count) + " elements of " + std::to_string(element_size) + " bytes");
  }
}

namespace {
// Reads every element of a string attribute, fixed or variable length.
std::vector<std::string> read_strings(hid_t object, const std::string& name) {
  Handle attr = attribute_handle(H5Aopen(object, name.c_str(), H5P_DEFAULT));
  if (!attr) fail(object, "@" + name, "expected a readable attribute, found none");
  Handle type = type_handle(H5Aget_type(attr.get()));
  if (H5Tget_class(type.get()) != H5T_STRING) {
    fail(object, "@" + name, "expected a string attribute, found another type");
  }
  Handle space = space_handle(H5Aget_space(attr.get()));
  const hssize_t count = H5Sget_simple_extent_npoints(space.get());
  std::vector<std::string> result;
  if (count <= 0) return result;
  const auto n = static_cast<std::size_t>(count);
  require_attribute_fits(object, name, n, H5Tget_size(type.get()));
  Handle memtype = type_handle(H5Tcopy(H5T_C_S1));
  H5Tset_cset(memtype.get(), H5Tget_cset(type.get()));
  if (H5Tis_variable_str(type.get()) > 0) {
    H5Tset_size(memtype.get(), H5T_VARIABLE);
    require_safe_string_attribute(object, name, n);
    std::vector<char*> buffer(n, nullptr);
    if (H5Aread(attr.get(), memtype.get(), buffer.data()) < 0) {
      fail(object, "@" + name, "expected a readable string attribute, found unreadable data");
    }
    for (char* s : buffer) result.emplace_back(s != nullptr ? s : "");
    H5Dvlen_reclaim(memtype.get(), space.get(), H5P_DEFAULT, buffer.data());
  } else {
    const std::size_t size = H5Tget_size(type.get());
    H5Tset_size(memtype.get(), size);
    H5Tset_strpad(memtype.get(), H5Tget_strpad(type.get()));
    std::vector<char> buffer(n * size + 1, '\0');
    if (H5Aread(attr.get(), memtype.get(), buffer.data()) < 0) {
      fail(object, "@" + name, "expected a readable string attribute, found unreadable data");
    }
    for (std::size_t k = 0; k < n; ++k) {
      std::string s(buffer.data() + k * size, size);
      s.erase(std::find(s.begin(), s.end(), '\0'), s.end());
      while (!s.empty() && s.back() == ' ') s.pop_back();
      result.push_back(std::move(s));
    }
  }
  return result;
}
}  // namespace

std::optional<std::string> read_string_attribute(hid_t object, const std::string& name) {
  if (!has_attribute(object, name)) return std::nullopt;
  std::vector<std::string> values = read_strings(object, name);
  if (values.size() != 1) {
    fail(object, "@" + name,
         "expected one string, found " + std::to_string(values.size()) + " strings");
  }
  return values.front();
}

std::vector<std::string> read_string_array_attribute(hid_t object, const std::string& name) {
  if (!has_attribute(object, name)) return {};
  return read_strings(object, name);
}

std::vector<std::int64_t> read_int_array_attribute(hid_t object, const std::string& name) {
  if (!has_attribute(object, name)) return {};
  Handle attr = attribute_handle(H5Aopen(object, name.c_str(), H5P_DEFAULT));
  Handle type = type_handle(H5Aget_type(attr.get()));
  if (H5Tget_class(type.get()) != H5T_INTEGER) {
    fail(object, "@" + name, "expected an integer attribute, found another type");
  }
  Handle space = space_handle(H5Aget_space(attr.get()));
  const hssize_t count = H5Sget_simple_extent_npoints(space.get());
  require_attribute_fits(object, name, static_cast<std::size_t>(std::max<hssize_t>(count, 0)), 8);
  std::vector<std::int64_t> values(static_cast<std::size_t>(std::max<hssize_t>(count, 0)));
  if (!values.empty() && H5Aread(attr.get(), H5T_NATIVE_INT64, values.data()) < 0) {
    fail(object, "@" + name, "expected a readable integer attribute, found unreadable data");
  }
  return values;
}

Handle vlen_string_type() {
  Handle type = type_handle(H5Tcopy(H5T_C_S1));
  H5Tset_size(type.get(), H5T_VARIABLE);
  H5Tset_cset(type.get(), H5T_CSET_UTF8);
  return type;
}

namespace {
void write_attribute(hid_t object, const std::string& name, hid_t file_type, hid_t memtype,
                     hid_t space, const void* buffer) {
  if (has_attribute(object, name)) H5Adelete(object, name.c_str());
  Handle attr = attribute_handle(
      H5Acreate2(object, name.c_str(), file_type, space, H5P_DEFAULT, H5P_DEFAULT));
  if (!attr || H5Awrite(attr.get(), memtype, buffer) < 0) {
    fail(object, "@" + name, "expected a writable attribute, found that HDF5 refused it");
  }
}
}  // namespace

void write_string_attribute(hid_t object, const std::string& name, const std::string& value) {
  Handle type = vlen_string_type();
  Handle space = space_handle(H5Screate(H5S_SCALAR));
  const char* data = value.c_str();
  write_attribute(object, name, type.get(), type.get(), space.get(), &data);
}

void write_string_array_attribute(hid_t object, const std::string& name,
                                  const std::vector<std::string>& values) {
  Handle type = vlen_string_type();
  const hsize_t n = values.size();
  Handle space = space_handle(H5Screate_simple(1, &n, nullptr));
  std::vector<const char*> data;
  data.reserve(values.size());
  for (const std::string& v : values) data.push_back(v.c_str());
  write_attribute(object, name, type.get(), type.get(), space.get(), data.data());
}

void write_int_array_attribute(hid_t object, const std::string& name,
                               const std::vector<std::int32_t>& values) {
  const hsize_t n = values.size();
  Handle space = space_handle(H5Screate_simple(1, &n, nullptr));
  write_attribute(object, name, H5T_STD_I32LE, H5T_NATIVE_INT32, space.get(), values.data());
}

void write_int_attribute(hid_t object, const std::string& name, std::int64_t value) {
  Handle space = space_handle(H5Screate(H5S_SCALAR));
  write_attribute(object, name, H5T_STD_I64LE, H5T_NATIVE_INT64, space.get(), &value);
}

void write_double_attribute(hid_t object, const std::string& name, double value) {
  Handle space = space_handle(H5Screate(H5S_SCALAR));
  write_attribute(object, name, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, space.get(), &value);
}

}  // namespace gran::formats::detail
