#include "hdf5_io.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstring>
#include <mutex>
#include <system_error>
#include <thread>

#include "ordered_write_driver.hpp"

namespace gran::formats::detail {

void silence_hdf5_errors() {
  // A thread-safe HDF5 keeps the automatic printing per thread, so each thread that reads
  // (the analyses' workers, Python's thread pools) silences its own.
  thread_local const bool silenced = [] {
    H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
    return true;
  }();
  (void)silenced;
}

namespace {
/// The name HDF5's `get` (H5Fget_name, H5Iget_name: asked first for the length, then filled)
/// gives `object`, or `unknown` if it has none.
std::string name_from(ssize_t (*get)(hid_t, char*, std::size_t), hid_t object,
                      const char* unknown) {
  const ssize_t size = get(object, nullptr, 0);
  if (size <= 0) return unknown;
  std::string name(static_cast<std::size_t>(size) + 1, '\0');
  get(object, name.data(), name.size());
  name.resize(static_cast<std::size_t>(size));
  return name;
}
}  // namespace

std::string file_name_of(hid_t object) {
  return name_from(H5Fget_name, object, "<unknown file>");
}

std::string path_of(hid_t object) {
  return name_from(H5Iget_name, object, "/");
}

void fail(hid_t object, const std::string& what) {
  throw FormatError(file_name_of(object), path_of(object), what);
}

void fail(hid_t object, const std::string& relative, const std::string& what) {
  throw FormatError(file_name_of(object), join(path_of(object), relative), what);
}

std::string join(const std::string& base, const std::string& name) {
  if (name.empty()) return base;
  if (name.front() == '@') return base + name;
  if (name.front() == '/') return name;
  if (base.empty() || base.back() == '/') return base + name;
  return base + "/" + name;
}

namespace {
// Access properties of files gran writes: the ordered-write driver puts each flush's writes on
// disk in a crash-safe order (ordered_write_driver.hpp, data-schema/on-disk.md).
Handle writer_access() {
  Handle fapl = plist_handle(H5Pcreate(H5P_FILE_ACCESS));
  use_ordered_write_driver(fapl.get());
  return fapl;
}

/// True if this process already has `path` open through HDF5 (e.g. in h5py).
bool open_in_this_process(const std::filesystem::path& path) {
  const ssize_t count = H5Fget_obj_count(H5F_OBJ_ALL, H5F_OBJ_FILE);
  if (count <= 0) return false;
  std::vector<hid_t> ids(static_cast<std::size_t>(count));
  const ssize_t listed = H5Fget_obj_ids(H5F_OBJ_ALL, H5F_OBJ_FILE, ids.size(), ids.data());
  std::error_code ec;
  for (ssize_t k = 0; k < listed; ++k) {
    if (std::filesystem::equivalent(path, file_name_of(ids[static_cast<std::size_t>(k)]), ec)) {
      return true;
    }
  }
  return false;
}

// Access properties of files opened for reading: through checked_read_driver, so that a
// damaged address makes HDF5 fail the read instead of crashing. A file this process already
// has open (h5py, a writer) is opened with the default driver instead: HDF5 shares an open
// file, with its changes not yet flushed, only with an open through the same driver.
Handle reader_access(const std::filesystem::path& path) {
  Handle fapl = plist_handle(H5Pcreate(H5P_FILE_ACCESS));
  if (!open_in_this_process(path)) H5Pset_driver(fapl.get(), checked_read_driver(), nullptr);
  return fapl;
}
}  // namespace

Handle create_file(const std::filesystem::path& path) {
  silence_hdf5_errors();
  // The earliest object formats on purpose (data-schema/on-disk.md): version-1 object headers
  // and chunk-index B-trees carry no checksums, so a write that a SIGKILL cuts at a page
  // boundary inside a block rewritten in place leaves its old entries readable instead of
  // failing the whole block. No free-space tracking: space a frame frees (a chunk rewritten at
  // a new size) is never reused, so no write of a later frame lands where the file on disk
  // still points. That strategy is recorded in a version-2 superblock, whose "open for write"
  // flag HDF5 1.10 does not enforce: a killed writer leaves a file every reader opens.
  Handle fcpl = plist_handle(H5Pcreate(H5P_FILE_CREATE));
  H5Pset_file_space_strategy(fcpl.get(), H5F_FSPACE_STRATEGY_NONE, false, 1);
#ifdef GRAN_STRESS_ISTORE_K
  // Stress builds only: a small chunk-index node size makes index splits frequent, so that
  // kill tests reach them in every run.
  H5Pset_istore_k(fcpl.get(), GRAN_STRESS_ISTORE_K);
#endif
  Handle file =
      file_handle(H5Fcreate(path.c_str(), H5F_ACC_TRUNC, fcpl.get(), writer_access().get()));
  if (!file) {
    throw FormatError(path.string(), "/",
                      "expected a writable location, found that the file cannot be created");
  }
  return file;
}

namespace {
/// True if another process holds the exclusive lock HDF5 takes for a file open for writing.
bool locked_by_writer(const std::filesystem::path& path) {
  const int fd = ::open(path.c_str(), O_RDONLY);
  if (fd < 0) return false;
  const bool locked = flock(fd, LOCK_SH | LOCK_NB) != 0 && errno == EWOULDBLOCK;
  if (!locked) flock(fd, LOCK_UN);
  ::close(fd);
  return locked;
}
}  // namespace

Handle open_file(const std::filesystem::path& path, bool writable) {
  silence_hdf5_errors();
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) {
    throw FormatError(path.string(), "/", "expected an existing file, found nothing");
  }
  if (std::filesystem::is_directory(path, ec)) {
    throw FormatError(path.string(), "/", "expected an HDF5 file, found a directory");
  }
  if (H5Fis_hdf5(path.c_str()) <= 0) {
    throw FormatError(path.string(), "/",
                      "expected an HDF5 file, found no HDF5 signature (not an HDF5 file)");
  }
  // Files written before rows were staged outside the extents (data-schema/on-disk.md) can hold
  // completed frames past the end of allocation (EOA) the superblock last recorded. Readers
  // open with SWMR_READ, which checks addresses against the end of the file instead, reading
  // metadata once (SWMR readers otherwise retry a failed checksum with a doubling sleep, which
  // hangs on a damaged file) and without a file lock (a running writer holds one; the file is
  // consistent at every moment). A writer first moves the EOA to the end of the file, as
  // `h5clear --increment 0` would.
  if (!writable) {
    // First as h5py and MDAnalysis open a file (default locking, no SWMR): HDF5 refuses to open
    // one file twice in a process with different flags, and a program may mix gran and h5py.
    // A file whose EOA falls short of its end is reopened the careful way below.
    Handle plain = file_handle(H5Fopen(path.c_str(), H5F_ACC_RDONLY, reader_access(path).get()));
    haddr_t eoa = 0;
    if (plain && H5Fget_eoa(plain.get(), &eoa) >= 0 &&
        eoa >= static_cast<haddr_t>(std::filesystem::file_size(path, ec))) {
      return plain;
    }
  }
  Handle fapl = writable ? writer_access() : reader_access(path);
  if (!writable) {
    H5Pset_metadata_read_attempts(fapl.get(), 1);
    H5Pset_file_locking(fapl.get(), false, true);
  }
  const unsigned flags = writable ? H5F_ACC_RDWR : H5F_ACC_RDONLY | H5F_ACC_SWMR_READ;
  Handle file = file_handle(H5Fopen(path.c_str(), flags, fapl.get()));
  // A file that a running writer holds locked can be caught in the middle of a flush (its
  // superblock already names space not yet written): a reader tries again a few times, for at
  // most a second, then says plainly what is going on.
  const bool being_written = !file && !writable && locked_by_writer(path);
  for (int attempt = 0; being_written && !file && attempt < 40; ++attempt) {
    std::this_thread::sleep_for(std::chrono::milliseconds(25));
    file = file_handle(H5Fopen(path.c_str(), flags, fapl.get()));
  }
  if (!file && being_written) {
    throw FormatError(path.string(), "/",
                      "expected a file no program is writing, found one that a running program "
                      "(e.g. gran-sim) holds open for writing and that could not be read between "
                      "its frames; read it again, or once the writer has finished (a writer "
                      "stopped with SIGINT keeps every finished frame)");
  }
  if (!file && writable && locked_by_writer(path)) {
    throw FormatError(path.string(), "/",
                      "expected a file no other program is writing, found one that a running "
                      "program (e.g. gran-sim) holds open for writing");
  }
  if (file && writable && H5Fincrement_filesize(file.get(), 0) < 0) {
    throw FormatError(path.string(), "/",
                      "expected to extend the file's allocation to its end, found an HDF5 error");
  }
  if (!file) {
    throw FormatError(path.string(), "/",
                      std::string("expected a readable HDF5 file, found one HDF5 cannot open "
                                  "(truncated, damaged") +
                          (writable ? ", read-only or locked by another writer)" : ")"));
  }
  return file;
}

std::optional<ObjectInfo> object_info(hid_t loc, const std::string& path) {
  const char* name = path.empty() ? "." : path.c_str();
  constexpr unsigned fields = H5O_INFO_BASIC | H5O_INFO_NUM_ATTRS;
#if H5_VERSION_GE(1, 12, 0)
  H5O_info2_t info;
  haddr_t address = HADDR_UNDEF;
  if (H5Oget_info_by_name3(loc, name, &info, fields, H5P_DEFAULT) < 0 ||
      H5VLnative_token_to_addr(loc, info.token, &address) < 0) {
    return std::nullopt;
  }
  return ObjectInfo{info.type, address, info.num_attrs};
#else
  H5O_info_t info;
  if (H5Oget_info_by_name2(loc, name, &info, fields, H5P_DEFAULT) < 0) return std::nullopt;
  return ObjectInfo{info.type, info.addr, info.num_attrs};
#endif
}

namespace {
bool is_group(hid_t loc, const std::string& path) {
  const auto info = object_info(loc, path);
  return info && info->type == H5O_TYPE_GROUP;
}
}  // namespace

bool exists(hid_t loc, const std::string& path) {
  if (path.empty() || path == "/") return true;
  std::string prefix;
  std::size_t start = 0;
  if (path.front() == '/') {
    prefix = "/";
    start = 1;
  }
  while (start <= path.size()) {
    const std::size_t end = std::min(path.find('/', start), path.size());
    if (end > start) {
      const std::string parent = prefix.size() > 1 ? prefix.substr(0, prefix.size() - 1) : prefix;
      prefix += path.substr(start, end - start);
      const htri_t link = H5Lexists(loc, prefix.c_str(), H5P_DEFAULT);
      // A group whose links HDF5 cannot look up is damaged, which is not the same as a missing
      // object: said here, so that a resume refuses the file before its writer reopens it.
      if (link < 0 && is_group(loc, parent)) {
        fail(loc, parent, "expected a group whose links can be read, found one HDF5 cannot read");
      }
      if (link <= 0) return false;
      if (H5Oexists_by_name(loc, prefix.c_str(), H5P_DEFAULT) <= 0) return false;
      prefix += "/";
    }
    start = end + 1;
  }
  return true;
}

ObjectKind kind_of(hid_t loc, const std::string& path) {
  if (!exists(loc, path)) return ObjectKind::none;
  const auto info = object_info(loc, path);
  if (!info) return ObjectKind::none;
  switch (info->type) {
    case H5O_TYPE_GROUP:
      return ObjectKind::group;
    case H5O_TYPE_DATASET:
      return ObjectKind::dataset;
    default:
      return ObjectKind::other;
  }
}

namespace {
std::string kind_name(ObjectKind kind) {
  switch (kind) {
    case ObjectKind::none:
      return "nothing";
    case ObjectKind::group:
      return "a group";
    case ObjectKind::dataset:
      return "a dataset";
    case ObjectKind::other:
      return "a named datatype";
  }
  return "something else";
}
}  // namespace

Handle open_group(hid_t loc, const std::string& path) {
  silence_hdf5_errors();
  const ObjectKind kind = kind_of(loc, path);
  if (kind != ObjectKind::group) fail(loc, path, "expected a group, found " + kind_name(kind));
  Handle group = group_handle(H5Gopen2(loc, path.c_str(), H5P_DEFAULT));
  if (!group) fail(loc, path, "expected a readable group, found one HDF5 cannot open");
  return group;
}

Handle open_dataset(hid_t loc, const std::string& path) {
  silence_hdf5_errors();
  const ObjectKind kind = kind_of(loc, path);
  if (kind != ObjectKind::dataset) {
    fail(loc, path, "expected a dataset, found " + kind_name(kind));
  }
  require_safe_virtual_layout(loc, path);
  Handle dataset = dataset_handle(H5Dopen2(loc, path.c_str(), H5P_DEFAULT));
  if (!dataset) fail(loc, path, "expected a readable dataset, found one HDF5 cannot open");
  return dataset;
}

namespace {
struct Link {
  std::string name;
  std::int64_t creation_order;
  bool has_creation_order;
};

herr_t collect_link(hid_t, const char* name, const H5L_info_t* info, void* data) {
  static_cast<std::vector<Link>*>(data)->push_back({name, info->corder, info->corder_valid > 0});
  return 0;
}
}  // namespace

std::vector<std::string> children(hid_t group) {
  // Native order, sorted here: for name or creation order HDF5 first builds a table of a large
  // group's links, and when a damaged link stops it part way, frees entries it never set (a
  // crash); native order walks the group's own index.
  require_readable_link_messages(group);
  std::vector<Link> links;
  hsize_t position = 0;
  if (H5Literate(group, H5_INDEX_NAME, H5_ITER_NATIVE, &position, collect_link, &links) < 0) {
    fail(group, "expected a group whose links can be listed, found an unreadable group");
  }
  const bool by_creation =
      std::all_of(links.begin(), links.end(), [](const Link& l) { return l.has_creation_order; });
  std::sort(links.begin(), links.end(), [by_creation](const Link& x, const Link& y) {
    if (by_creation && x.creation_order != y.creation_order) {
      return x.creation_order < y.creation_order;
    }
    return x.name < y.name;
  });
  std::vector<std::string> names;
  names.reserve(links.size());
  for (Link& l : links) names.push_back(std::move(l.name));
  return names;
}

std::vector<hsize_t> shape_of(hid_t dataset) {
  Handle space = space_handle(H5Dget_space(dataset));
  if (!space) fail(dataset, "expected a readable dataspace, found none");
  const int rank = H5Sget_simple_extent_ndims(space.get());
  if (rank < 0) fail(dataset, "expected a simple dataspace, found another kind");
  std::vector<hsize_t> dims(static_cast<std::size_t>(rank));
  if (rank > 0) H5Sget_simple_extent_dims(space.get(), dims.data(), nullptr);
  require_holdable(dataset, dims);
  return dims;
}

void require_holdable(hid_t dataset, const std::vector<hsize_t>& dims) {
  // A damaged dataspace can claim any size. Data stored in the file can expand by at most
  // deflate's ratio (about 1000:1), so a dataset claiming much more than that is refused here,
  // before anything allocates a buffer for it.
  hsize_t file_size = 0;
  Handle file = file_handle(H5Iget_file_id(dataset));
  if (!file || H5Fget_filesize(file.get(), &file_size) < 0) return;
  const long double limit = 2048.0L * static_cast<long double>(file_size) + 67108864.0L;
  long double bytes = static_cast<long double>(std::max<std::size_t>(type_size_of(dataset), 1));
  for (const hsize_t d : dims) bytes *= static_cast<long double>(d);
  if (bytes > limit) {
    fail(dataset, "expected a size this " + std::to_string(file_size) +
                      "-byte file can hold, found shape " + describe_shape(dims) +
                      " (a damaged dataspace?)");
  }
}

H5T_class_t type_class_of(hid_t dataset) {
  Handle type = type_handle(H5Dget_type(dataset));
  return H5Tget_class(type.get());
}

std::size_t type_size_of(hid_t dataset) {
  Handle type = type_handle(H5Dget_type(dataset));
  return H5Tget_size(type.get());
}

std::string describe_datatype(hid_t type) {
  const std::size_t bits = 8 * H5Tget_size(type);
  switch (H5Tget_class(type)) {
    case H5T_FLOAT:
      return "float" + std::to_string(bits);
    case H5T_INTEGER:
      return (H5Tget_sign(type) == H5T_SGN_NONE ? "uint" : "int") + std::to_string(bits);
    case H5T_STRING:
      return "string";
    case H5T_COMPOUND:
      return "compound";
    case H5T_ENUM:
      return "enum";
    default:
      return "another type";
  }
}

std::string describe_type(hid_t dataset) {
  Handle type = type_handle(H5Dget_type(dataset));
  return describe_datatype(type.get());
}

std::string describe_shape(const std::vector<hsize_t>& shape) {
  if (shape.empty()) return "scalar";
  std::string text;
  for (const hsize_t d : shape) {
    text += '[';
    text += std::to_string(d);
    text += ']';
  }
  return text;
}

namespace {

/// Rows [first, first + count) of a dataset of shape `dims` (all other axes whole): the file
/// selection and a matching memory space, shared by read_rows and append_rows.
struct RowSelection {
  Handle file;
  Handle memory;
};

RowSelection select_rows(hid_t dataset, const std::vector<hsize_t>& dims, hsize_t first,
                         hsize_t count) {
  std::vector<hsize_t> start(dims.size(), 0);
  std::vector<hsize_t> block = dims;
  start[0] = first;
  block[0] = count;
  Handle file_space = space_handle(H5Dget_space(dataset));
  if (H5Sselect_hyperslab(file_space.get(), H5S_SELECT_SET, start.data(), nullptr, block.data(),
                          nullptr) < 0) {
    fail(dataset, "expected rows " + std::to_string(first) + ".." +
                      std::to_string(first + count - 1) + " to be selectable, found HDF5 refused");
  }
  Handle mem_space =
      space_handle(H5Screate_simple(static_cast<int>(block.size()), block.data(), nullptr));
  return {std::move(file_space), std::move(mem_space)};
}

}  // namespace

void read_rows(hid_t dataset, hid_t memtype, hsize_t first, hsize_t count, void* buffer) {
  silence_hdf5_errors();
  if (count == 0) return;
  const std::vector<hsize_t> dims = shape_of(dataset);
  if (dims.empty() || first + count > dims[0]) {
    fail(dataset, "expected at least " + std::to_string(first + count) + " rows, found " +
                      (dims.empty() ? std::string("a scalar") : std::to_string(dims[0])));
  }
  const RowSelection rows = select_rows(dataset, dims, first, count);
  if (H5Dread(dataset, memtype, rows.memory.get(), rows.file.get(), H5P_DEFAULT, buffer) < 0) {
    fail(dataset, "expected readable rows " + std::to_string(first) + ".." +
                      std::to_string(first + count - 1) +
                      ", found data HDF5 cannot read or convert (damaged file or wrong type)");
  }
}

bool row_is_readable(hid_t dataset, hsize_t row) {
  silence_hdf5_errors();
  const std::vector<hsize_t> dims = shape_of(dataset);
  if (dims.empty() || row >= dims[0]) return false;
  // A chunk that was never written reads as the fill value without an error: for datasets
  // chunked one row per chunk, an unallocated chunk means the row was never written.
  Handle dcpl = plist_handle(H5Dget_create_plist(dataset));
  if (H5Pget_layout(dcpl.get()) == H5D_CHUNKED) {
    std::vector<hsize_t> chunk(dims.size());
    H5Pget_chunk(dcpl.get(), static_cast<int>(chunk.size()), chunk.data());
    if (chunk[0] == 1) {
      std::vector<hsize_t> offset(dims.size(), 0);
      offset[0] = row;
      unsigned filter_mask = 0;
      haddr_t address = HADDR_UNDEF;
      hsize_t size = 0;
      if (H5Dget_chunk_info_by_coord(dataset, offset.data(), &filter_mask, &address, &size) < 0 ||
          address == HADDR_UNDEF) {
        return false;
      }
    }
  }
  std::vector<hsize_t> start(dims.size(), 0);
  std::vector<hsize_t> block = dims;
  start[0] = row;
  block[0] = 1;
  std::size_t count = 1;
  for (const hsize_t d : block) count *= static_cast<std::size_t>(d);
  Handle file_space = space_handle(H5Dget_space(dataset));
  H5Sselect_hyperslab(file_space.get(), H5S_SELECT_SET, start.data(), nullptr, block.data(),
                      nullptr);
  Handle mem_space =
      space_handle(H5Screate_simple(static_cast<int>(block.size()), block.data(), nullptr));
  std::vector<double> scratch(count);
  return H5Dread(dataset, H5T_NATIVE_DOUBLE, mem_space.get(), file_space.get(), H5P_DEFAULT,
                 scratch.data()) >= 0;
}

void read_all(hid_t dataset, hid_t memtype, void* buffer) {
  silence_hdf5_errors();
  if (H5Dread(dataset, memtype, H5S_ALL, H5S_ALL, H5P_DEFAULT, buffer) < 0) {
    fail(dataset, "expected readable numeric data, found data HDF5 cannot read or convert (" +
                      describe_type(dataset) + ")");
  }
}

namespace {
std::size_t element_count(hid_t dataset) {
  std::size_t n = 1;
  for (const hsize_t d : shape_of(dataset)) n *= static_cast<std::size_t>(d);
  return n;
}

void require_numeric(hid_t dataset) {
  const H5T_class_t cls = type_class_of(dataset);
  if (cls != H5T_FLOAT && cls != H5T_INTEGER) {
    fail(dataset, "expected a numeric dataset, found " + describe_type(dataset));
  }
}
}  // namespace

std::vector<double> read_doubles(hid_t dataset) {
  require_numeric(dataset);
  std::vector<double> values(element_count(dataset));
  if (!values.empty()) read_all(dataset, H5T_NATIVE_DOUBLE, values.data());
  return values;
}

std::vector<std::int64_t> read_int64s(hid_t dataset) {
  require_numeric(dataset);
  std::vector<std::int64_t> values(element_count(dataset));
  if (!values.empty()) read_all(dataset, H5T_NATIVE_INT64, values.data());
  return values;
}

namespace {
template <typename T>
std::vector<T> read_series(hid_t dataset, hid_t memtype) {
  require_numeric(dataset);
  const std::vector<hsize_t> dims = shape_of(dataset);
  if (dims.size() != 1) fail(dataset, "expected shape [F], found " + describe_shape(dims));
  std::vector<T> values(static_cast<std::size_t>(dims[0]));
  if (values.empty()) return values;
  if (H5Dread(dataset, memtype, H5S_ALL, H5S_ALL, H5P_DEFAULT, values.data()) >= 0) return values;
  values.pop_back();
  read_rows(dataset, memtype, 0, values.size(), values.data());
  return values;
}
}  // namespace

std::vector<double> read_series_doubles(hid_t dataset) {
  return read_series<double>(dataset, H5T_NATIVE_DOUBLE);
}

std::vector<std::int64_t> read_series_int64s(hid_t dataset) {
  return read_series<std::int64_t>(dataset, H5T_NATIVE_INT64);
}

namespace {
Handle intermediate_lcpl() {
  Handle lcpl = plist_handle(H5Pcreate(H5P_LINK_CREATE));
  H5Pset_create_intermediate_group(lcpl.get(), 1);
  H5Pset_char_encoding(lcpl.get(), H5T_CSET_UTF8);
  return lcpl;
}
}  // namespace

Handle create_group(hid_t loc, const std::string& path, bool track_order) {
  Handle lcpl = intermediate_lcpl();
  Handle gcpl = plist_handle(H5Pcreate(H5P_GROUP_CREATE));
  if (track_order) {
    H5Pset_link_creation_order(gcpl.get(), H5P_CRT_ORDER_TRACKED | H5P_CRT_ORDER_INDEXED);
  }
  Handle group = group_handle(H5Gcreate2(loc, path.c_str(), lcpl.get(), gcpl.get(), H5P_DEFAULT));
  if (!group) fail(loc, path, "expected to create a group, found that HDF5 refused it");
  return group;
}

Handle create_series(hid_t loc, const std::string& path, const SeriesLayout& layout) {
  std::vector<hsize_t> dims{0};
  dims.insert(dims.end(), layout.row_shape.begin(), layout.row_shape.end());
  std::vector<hsize_t> max_dims = dims;
  max_dims[0] = H5S_UNLIMITED;
  std::vector<hsize_t> chunk{std::max<hsize_t>(layout.chunk_rows, 1)};
  const std::vector<hsize_t>& tail =
      layout.chunk_tail.empty() ? layout.row_shape : layout.chunk_tail;
  for (const hsize_t d : tail) chunk.push_back(std::max<hsize_t>(d, 1));
  Handle space =
      space_handle(H5Screate_simple(static_cast<int>(dims.size()), dims.data(), max_dims.data()));
  Handle dcpl = plist_handle(H5Pcreate(H5P_DATASET_CREATE));
  H5Pset_chunk(dcpl.get(), static_cast<int>(chunk.size()), chunk.data());
  if (layout.compress) {
    H5Pset_shuffle(dcpl.get());
    H5Pset_deflate(dcpl.get(), 4);
  }
  Handle lcpl = intermediate_lcpl();
  Handle dataset = dataset_handle(H5Dcreate2(loc, path.c_str(), layout.file_type, space.get(),
                                             lcpl.get(), dcpl.get(), H5P_DEFAULT));
  if (!dataset) fail(loc, path, "expected to create a dataset, found that HDF5 refused it");
  return dataset;
}

void require_chunk_index(hid_t dataset) {
  Handle dcpl = plist_handle(H5Dget_create_plist(dataset));
  if (H5Pget_layout(dcpl.get()) != H5D_CHUNKED) return;
  Handle space = space_handle(H5Dget_space(dataset));
  hsize_t chunks = 0;
  if (H5Dget_num_chunks(dataset, space.get(), &chunks) < 0) {
    fail(dataset,
         "expected a readable chunk index, found one HDF5 cannot walk (a writer killed "
         "while it split the index of a file in the earliest HDF5 format)");
  }
}

void set_rows(hid_t dataset, hsize_t rows) {
  std::vector<hsize_t> dims = shape_of(dataset);
  dims[0] = rows;
  if (H5Dset_extent(dataset, dims.data()) < 0) {
    fail(dataset, "expected an extendible dataset, found that its extent cannot change");
  }
}

void append_rows(hid_t dataset, hid_t memtype, const void* buffer, hsize_t count) {
  if (count == 0) return;
  std::vector<hsize_t> dims = shape_of(dataset);
  const hsize_t first = dims[0];
  dims[0] = first + count;
  if (H5Dset_extent(dataset, dims.data()) < 0) {
    fail(dataset, "expected an extendible dataset, found that its extent cannot change");
  }
  const RowSelection rows = select_rows(dataset, dims, first, count);
  if (H5Dwrite(dataset, memtype, rows.memory.get(), rows.file.get(), H5P_DEFAULT, buffer) < 0) {
    fail(dataset, "expected to write rows, found that HDF5 refused (disk full or file closed?)");
  }
}

void write_array(hid_t loc, const std::string& path, hid_t file_type, hid_t memtype,
                 const std::vector<hsize_t>& shape, const void* buffer) {
  Handle space = space_handle(
      shape.empty() ? H5Screate(H5S_SCALAR)
                    : H5Screate_simple(static_cast<int>(shape.size()), shape.data(), nullptr));
  Handle lcpl = intermediate_lcpl();
  Handle dataset = dataset_handle(
      H5Dcreate2(loc, path.c_str(), file_type, space.get(), lcpl.get(), H5P_DEFAULT, H5P_DEFAULT));
  if (!dataset || H5Dwrite(dataset.get(), memtype, H5S_ALL, H5S_ALL, H5P_DEFAULT, buffer) < 0) {
    fail(loc, path, "expected to write a dataset, found that HDF5 refused it");
  }
}

void write_string_dataset(hid_t loc, const std::string& path, const std::string& value) {
  Handle type = vlen_string_type();
  const char* data = value.c_str();
  write_array(loc, path, type.get(), type.get(), {}, &data);
}

}  // namespace gran::formats::detail
