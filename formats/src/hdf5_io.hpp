#pragma once
// Private to gran::formats: the few HDF5 operations the writer, reader and validator share.
// Every failure throws FormatError `file: /hdf5/path: ...`; HDF5's own error stack is silenced.

#include <hdf5.h>

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "gran/formats/error.hpp"
#include "hdf5_handles.hpp"

namespace gran::formats::detail {

/// Turns off HDF5's automatic error-stack printing for the calling thread (once per thread;
/// every open and read calls it).
void silence_hdf5_errors();

/// The file name and HDF5 path of an open object, for messages.
std::string file_name_of(hid_t object);
std::string path_of(hid_t object);
[[noreturn]] void fail(hid_t object, const std::string& what);
[[noreturn]] void fail(hid_t object, const std::string& relative, const std::string& what);

/// Joins an HDF5 path and a relative name.
std::string join(const std::string& base, const std::string& name);

// --- files -----------------------------------------------------------------------------------
Handle create_file(const std::filesystem::path& path);
/// Opens an existing HDF5 file; `display` names it in messages.
Handle open_file(const std::filesystem::path& path, bool writable);
/// The read-only HDF5 file driver readers use: the default driver's reads, without the metadata
/// accumulator, refusing reads outside the file's address space (checked_read_driver.cpp).
hid_t checked_read_driver();

/// Refuse (FormatError naming the attribute or dataset) a variable-length string value whose
/// global heap ID HDF5 1.10 would follow out of bounds (heap_guards.cpp): `count` values of
/// attribute `name` on `object`, or of `dataset`. Checked where gran can find the stored value
/// (files opened through checked_read_driver); a no-op elsewhere and on HDF5 1.14, which
/// refuses such a string itself.
void require_safe_string_attribute(hid_t object, const std::string& name, std::size_t count);
void require_safe_string_dataset(hid_t dataset, std::size_t count);
/// Refuse a virtual dataset `path` (below `loc`) whose mappings HDF5 1.10 would decode past its
/// arrays: their heap object must exist and match its checksum. A no-op for other layouts.
void require_safe_virtual_layout(hid_t loc, const std::string& path);
/// Refuse a group whose header holds a link message HDF5 1.10 cannot decode (listing such a
/// group frees memory HDF5 never allocated); a no-op on 1.14, which refuses the listing.
void require_readable_link_messages(hid_t group);

// --- navigation ------------------------------------------------------------------------------
/// What gran reads of an object's header info. HDF5 1.10 names an object by its header's
/// address, 1.12 and later by an object token; gran's files are all in HDF5's native format,
/// where a token converts to that address.
struct ObjectInfo {
  H5O_type_t type = H5O_TYPE_UNKNOWN;
  haddr_t address = HADDR_UNDEF;  ///< the object header's file address
  hsize_t attributes = 0;         ///< number of attributes
};
/// The object at `path` below `loc` (empty: `loc` itself), or nothing if HDF5 cannot read it.
std::optional<ObjectInfo> object_info(hid_t loc, const std::string& path = {});
/// True if every component of the relative (or absolute) `path` exists below `loc`.
bool exists(hid_t loc, const std::string& path);
enum class ObjectKind { none, group, dataset, other };
ObjectKind kind_of(hid_t loc, const std::string& path);
Handle open_group(hid_t loc, const std::string& path);
Handle open_dataset(hid_t loc, const std::string& path);
/// Child link names of a group, in creation order when the group tracks it, else by name.
std::vector<std::string> children(hid_t group);

// --- dataset shape and type --------------------------------------------------------------
/// The dataset's dimensions; fails if they claim more data than the file could hold.
std::vector<hsize_t> shape_of(hid_t dataset);
/// Fails if a dataset of shape `dims` holds more bytes than its file could expand to.
void require_holdable(hid_t dataset, const std::vector<hsize_t>& dims);
H5T_class_t type_class_of(hid_t dataset);
std::size_t type_size_of(hid_t dataset);
std::string describe_datatype(hid_t type);  ///< e.g. "float32", "int64", "string", "compound"
std::string describe_type(hid_t dataset);   ///< describe_datatype of the dataset's type
std::string describe_shape(const std::vector<hsize_t>& shape);  ///< e.g. "[10][4][2]" or "scalar"

/// Reads rows [first, first + count) along dimension 0 (all of the trailing dimensions),
/// converting to `memtype`.
void read_rows(hid_t dataset, hid_t memtype, hsize_t first, hsize_t count, void* buffer);
void read_all(hid_t dataset, hid_t memtype, void* buffer);
/// True if row `row` of the dataset can be read (its chunk is inside the file). Used to drop a
/// last frame whose metadata reached the disk before its data when a writer was killed.
bool row_is_readable(hid_t dataset, hsize_t row);
std::vector<double> read_doubles(hid_t dataset);
std::vector<std::int64_t> read_int64s(hid_t dataset);
/// Like read_doubles / read_int64s for a 1-D per-frame series, but a last row that cannot be
/// read (a killed writer's torn last frame) is dropped instead of failing.
std::vector<double> read_series_doubles(hid_t dataset);
std::vector<std::int64_t> read_series_int64s(hid_t dataset);

// --- attributes ------------------------------------------------------------------------------
bool has_attribute(hid_t object, const std::string& name);
/// Fails if an attribute of `count` elements of `element_size` bytes exceeds its file.
void require_attribute_fits(hid_t object, const std::string& name, std::size_t count,
                            std::size_t element_size);
/// H5T_NO_CLASS if absent.
H5T_class_t attribute_class(hid_t object, const std::string& name);
/// A string attribute, fixed or variable length, scalar or a one-element array.
std::optional<std::string> read_string_attribute(hid_t object, const std::string& name);
std::vector<std::string> read_string_array_attribute(hid_t object, const std::string& name);
std::vector<std::int64_t> read_int_array_attribute(hid_t object, const std::string& name);
void write_string_attribute(hid_t object, const std::string& name, const std::string& value);
void write_string_array_attribute(hid_t object, const std::string& name,
                                  const std::vector<std::string>& values);
void write_int_array_attribute(hid_t object, const std::string& name,
                               const std::vector<std::int32_t>& values);
void write_int_attribute(hid_t object, const std::string& name, std::int64_t value);
void write_double_attribute(hid_t object, const std::string& name, double value);

/// Variable-length UTF-8 string type (caller owns).
Handle vlen_string_type();

// --- writing ---------------------------------------------------------------------------------
Handle create_group(hid_t loc, const std::string& path, bool track_order = false);

struct SeriesLayout {
  hid_t file_type;                  ///< e.g. H5T_IEEE_F64LE
  std::vector<hsize_t> row_shape;   ///< trailing dimensions of one row, e.g. {N, 2}; {} for [F]
  hsize_t chunk_rows;               ///< rows per chunk
  std::vector<hsize_t> chunk_tail;  ///< chunk size of the trailing dims (defaults to row_shape)
  bool compress;                    ///< deflate 4 + shuffle
};
/// Creates an extendible dataset [0][row_shape...] with unlimited first dimension.
Handle create_series(hid_t loc, const std::string& path, const SeriesLayout& layout);
/// Grows the dataset by `count` rows and writes them from `buffer` (in `memtype`).
void append_rows(hid_t dataset, hid_t memtype, const void* buffer, hsize_t count);
/// Fails unless every entry of the dataset's chunk index can be read (no-op if not chunked).
void require_chunk_index(hid_t dataset);
/// Sets the number of rows (shrinks or grows).
void set_rows(hid_t dataset, hsize_t rows);
/// Writes a fixed dataset with the given shape ({} = scalar).
void write_array(hid_t loc, const std::string& path, hid_t file_type, hid_t memtype,
                 const std::vector<hsize_t>& shape, const void* buffer);
void write_string_dataset(hid_t loc, const std::string& path, const std::string& value);

}  // namespace gran::formats::detail
