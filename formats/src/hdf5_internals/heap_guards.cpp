// Private to gran::formats: checks of stored references HDF5 1.10 follows unchecked, made
// before HDF5 reads them (declared in hdf5_io.hpp).
//
// HDF5 1.10 trusts two kinds of reference into a global heap collection (an address and an
// object index in it), and h5py crashes with it on a file where either is damaged:
// - A variable-length string is stored as its length and such an ID. HDF5 looks the index up
//   in an array sized for the collection without checking it (an index past the array, or one
//   no object has, is a segmentation fault) and copies the object's whole size into a buffer
//   sized by the stored length (a longer object overruns it).
// - A virtual dataset's layout names the heap object holding its mappings, whose selections
//   HDF5 decodes into fixed-size arrays before it verifies the block's checksum (a damaged
//   rank overruns them).
// The same header walk serves one more defect: HDF5 lists the links of a group that keeps them
// as messages in its header by first building a table of them, and when a damaged message
// stops it, frees entries it never set.
// HDF5 offers no call that returns those stored bytes without following them, so these checks
// read them from the file: the messages of the object's header (versions 1 and 2), and a
// contiguous dataset's storage. Values stored where they cannot be found this way (attributes
// in dense storage, shared messages, compact datasets) are left to HDF5.
//
// HDF5 1.14.5 refuses a damaged string ID and a damaged link message itself, without reading
// or freeing outside its buffers (measured with each check off, under valgrind), so those two
// checks run on 1.10 only; it still overruns its arrays on a damaged mapping block.
// Verified on HDF5 1.10.8 and 1.14.5 (data-schema/on-disk.md).

#include <unistd.h>

#include <cerrno>
#include <cstdint>
#include <cstring>
#include <deque>
#include <optional>
#include <utility>
#include <variant>
#include <vector>

#include "hdf5_io.hpp"

// HDF5's checksum of metadata blocks (Jenkins' lookup3): exported by libhdf5, not declared in
// its public headers.
extern "C" std::uint32_t H5_checksum_metadata(const void* data, std::size_t len,
                                              std::uint32_t initval);

namespace gran::formats::detail {
namespace {

constexpr bool hdf5_follows_string_ids_and_links_unchecked = !H5_VERSION_GE(1, 14, 0);

std::uint64_t little_endian(const unsigned char* p, std::size_t size) {
  std::uint64_t value = 0;
  for (std::size_t k = size; k-- > 0;) value = (value << 8) | p[k];
  return value;
}

/// The bytes of a file read directly, through the descriptor of HDF5's open file (the checked
/// read driver's), so they are the bytes HDF5 itself reads.
class FileBytes {
 public:
  explicit FileBytes(int fd) : fd_(fd) {}

  /// [address, address + size), or nothing if any of it lies outside the file.
  std::optional<std::vector<unsigned char>> read(std::uint64_t address, std::size_t size) const {
    std::vector<unsigned char> bytes(size);
    std::size_t done = 0;
    while (done < size) {
      const ssize_t got =
          pread(fd_, bytes.data() + done, size - done, static_cast<off_t>(address + done));
      if (got < 0 && errno == EINTR) continue;
      if (got <= 0) return std::nullopt;
      done += static_cast<std::size_t>(got);
    }
    return bytes;
  }

 private:
  int fd_;
};

struct Sizes {
  std::size_t address = 8;  ///< the superblock's size of offsets
  std::size_t length = 8;   ///< and of lengths
};

// Bounds on the walk of a damaged object header: it may claim chunks of any size, or chain
// its continuation chunks in a loop.
constexpr std::size_t max_chunk_bytes = std::size_t{1} << 20;
constexpr int max_chunks = 64;

/// An object header's format (version 1 or 2) and the message chunks not yet read.
struct Header {
  int version = 0;
  bool creation_order = false;  ///< version 2: messages carry a creation-order field
  std::deque<std::pair<std::uint64_t, std::uint64_t>> pending;  ///< chunks still to read
};

/// The object header at `address`, or nothing if it is not one gran can walk.
std::optional<Header> header_at(const FileBytes& file, std::uint64_t address) {
  // The longest prefix: version 2 with times, attribute phase values and an 8-byte size.
  const auto prefix = file.read(address, 6 + 16 + 4 + 8);
  if (!prefix) return std::nullopt;
  const unsigned char* p = prefix->data();
  Header header;
  if (p[0] == 1) {  // version 1: version, reserved, messages (2), references (4), size (4), pad
    header.version = 1;
    header.pending.emplace_back(address + 16, little_endian(p + 8, 4));
    return header;
  }
  if (std::memcmp(p, "OHDR", 4) != 0 || p[4] != 2) return std::nullopt;
  header.version = 2;
  const unsigned flags = p[5];
  header.creation_order = (flags & 0x04) != 0;
  std::size_t at = 6;
  if ((flags & 0x20) != 0) at += 16;  // access, modification, change, birth times
  if ((flags & 0x10) != 0) at += 4;   // attribute phase change values
  const std::size_t size_field = std::size_t{1} << (flags & 0x03);
  header.pending.emplace_back(address + at + size_field, little_endian(p + at, size_field));
  return header;
}

/// Calls `visit(type, data, size, address)` for every unshared message of the object header
/// at `address` (its data, size and file address) until `visit` returns true; false if the
/// header could not be walked or no call returned true.
template <typename Visit>
bool find_message(const FileBytes& file, const Sizes& sizes, std::uint64_t address, Visit visit) {
  std::optional<Header> header = header_at(file, address);
  if (!header) return false;
  const std::size_t message_header = header->version == 1 ? 8 : (header->creation_order ? 6 : 4);
  for (int chunks = 0; !header->pending.empty() && chunks < max_chunks; ++chunks) {
    auto [chunk_address, chunk_size] = header->pending.front();
    header->pending.pop_front();
    if (chunk_size > max_chunk_bytes) return false;
    const auto bytes = file.read(chunk_address, static_cast<std::size_t>(chunk_size));
    if (!bytes) return false;
    std::size_t at = 0, end = bytes->size();
    if (header->version == 2 && chunks > 0) {  // "OCHK", messages, checksum
      if (end < 8 || std::memcmp(bytes->data(), "OCHK", 4) != 0) return false;
      at = 4;
      end -= 4;
    }
    while (at + message_header <= end) {
      const unsigned char* m = bytes->data() + at;
      const bool v1 = header->version == 1;
      const unsigned type = v1 ? static_cast<unsigned>(little_endian(m, 2)) : m[0];
      const auto size = static_cast<std::size_t>(little_endian(m + (v1 ? 2 : 1), 2));
      const unsigned flags = v1 ? m[4] : m[3];
      const std::size_t data = at + message_header;
      if (data + size > end) break;
      const unsigned char* d = bytes->data() + data;
      if (type == 0x10 && size >= sizes.address + sizes.length) {  // continuation
        header->pending.emplace_back(little_endian(d, sizes.address),
                                     little_endian(d + sizes.address, sizes.length));
      } else if ((flags & 0x02) == 0 && visit(type, d, size, chunk_address + data)) {
        return true;
      }
      at = data + size;
    }
  }
  return false;
}

/// Where the value of attribute `name` starts in the file, if its message is found in the
/// object header at `address`.
std::optional<std::uint64_t> attribute_value_address(const FileBytes& file, const Sizes& sizes,
                                                     std::uint64_t address,
                                                     const std::string& name) {
  std::optional<std::uint64_t> value;
  find_message(file, sizes, address,
               [&](unsigned type, const unsigned char* d, std::size_t size, std::uint64_t at) {
                 if (type != 0x0C || size < 8) return false;  // attribute messages only
                 const unsigned version = d[0];
                 const std::size_t name_size = little_endian(d + 2, 2);
                 const std::size_t type_size = little_endian(d + 4, 2);
                 const std::size_t space_size = little_endian(d + 6, 2);
                 const auto padded = [version](std::size_t n) {
                   return version == 1 ? (n + 7) / 8 * 8 : n;  // version 1 pads to 8 bytes
                 };
                 const std::size_t name_at = version == 3 ? 9 : 8;  // 3 adds a character set
                 const std::size_t value_at =
                     name_at + padded(name_size) + padded(type_size) + padded(space_size);
                 if (version < 1 || version > 3 || name_size != name.size() + 1 ||
                     value_at > size || std::memcmp(d + name_at, name.data(), name.size()) != 0) {
                   return false;
                 }
                 value = at + value_at;
                 return true;
               });
  return value;
}

/// A heap object found in its collection: where its data starts, and its size.
struct HeapObject {
  std::uint64_t address = 0;
  std::uint64_t size = 0;
};

/// Object `index` of the collection at `collection`, or why it cannot be read.
std::variant<HeapObject, std::string> heap_object(const FileBytes& file, const Sizes& sizes,
                                                  std::uint64_t collection, unsigned index) {
  const std::size_t header_size = 8 + sizes.length;  // "GCOL", version, 3 reserved, size
  const auto head = file.read(collection, header_size);
  static constexpr unsigned char signature[8] = {'G', 'C', 'O', 'L', 1, 0, 0, 0};
  if (!head || std::memcmp(head->data(), signature, 8) != 0) {
    return std::string("a global heap address holding no heap collection");
  }
  const std::uint64_t collection_size = little_endian(head->data() + 8, sizes.length);
  const std::size_t object_header = 8 + sizes.length;  // index, references, reserved, size
  // A damaged collection size can claim the rest of the file: the walk stops after as many
  // objects as a collection of HDF5's usual 4 KiB could hold, times 256.
  constexpr int max_objects = 1 << 16;
  std::uint64_t at = header_size;
  for (int objects = 0; objects < max_objects && at + object_header <= collection_size; ++objects) {
    const auto object = file.read(collection + at, object_header);
    if (!object) break;
    const auto found = static_cast<unsigned>(little_endian(object->data(), 2));
    const std::uint64_t size = little_endian(object->data() + 8, sizes.length);
    if (found == index && index != 0) return HeapObject{collection + at + object_header, size};
    const std::uint64_t step = found == 0 ? size : object_header + (size + 7) / 8 * 8;
    if (step == 0) break;
    at += step;
  }
  return "global heap object " + std::to_string(index) + ", which its collection does not hold";
}

/// Why HDF5 cannot safely read the string of `length` bytes whose heap ID is `id`, or nothing.
std::optional<std::string> heap_string_problem(const FileBytes& file, const Sizes& sizes,
                                               std::uint64_t length, const unsigned char* id) {
  const std::uint64_t collection = little_endian(id, sizes.address);
  // HDF5 follows every ID with a collection address, whatever the stored length.
  if (collection == 0) return std::nullopt;  // a null string
  const auto index = static_cast<unsigned>(little_endian(id + sizes.address, 4));
  const auto object = heap_object(file, sizes, collection, index);
  if (const auto* problem = std::get_if<std::string>(&object)) {
    return "a string stored in " + *problem;
  }
  const std::uint64_t size = std::get<HeapObject>(object).size;
  if (size != length) {
    return "a string of " + std::to_string(length) + " bytes whose heap object holds " +
           std::to_string(size);
  }
  return std::nullopt;
}

/// Checks the `count` stored strings starting at `value` in the file.
void check_values(hid_t owner, const std::string& relative, const FileBytes& file,
                  const Sizes& sizes, std::uint64_t value, std::size_t count) {
  const std::size_t element = 4 + sizes.address + 4;  // length, collection, index
  constexpr std::size_t max_checked = 4096;           // gran's string values are scalars
  if (count == 0 || count > max_checked) return;
  const auto bytes = file.read(value, count * element);
  if (!bytes) fail(owner, relative, "expected a string value inside the file, found it cut off");
  for (std::size_t k = 0; k < count; ++k) {
    const unsigned char* e = bytes->data() + k * element;
    if (const auto problem = heap_string_problem(file, sizes, little_endian(e, 4), e + 4)) {
      fail(owner, relative,
           "expected a readable variable-length string, found " + *problem + " (damaged)");
    }
  }
}

/// An object gran can check: its file's sizes and bytes, and its header's address.
struct Target {
  Sizes sizes;
  FileBytes file;
  std::uint64_t header = 0;
};

/// The file of `object` if gran's checked read driver opened it (then the bytes on disk are
/// what HDF5 reads: no writer of this process holds unflushed changes); `header` unset.
std::optional<Target> checkable(hid_t object) {
  Handle file = file_handle(H5Iget_file_id(object));
  if (!file) return std::nullopt;
  Handle access = plist_handle(H5Fget_access_plist(file.get()));
  if (!access || H5Pget_driver(access.get()) != checked_read_driver()) return std::nullopt;
  void* handle = nullptr;
  if (H5Fget_vfd_handle(file.get(), access.get(), &handle) < 0 || handle == nullptr) {
    return std::nullopt;
  }
  Handle create = plist_handle(H5Fget_create_plist(file.get()));
  Sizes sizes;
  if (!create || H5Pget_sizes(create.get(), &sizes.address, &sizes.length) < 0) return std::nullopt;
  if (sizes.address > 8 || sizes.length > 8) return std::nullopt;
  return Target{sizes, FileBytes(*static_cast<int*>(handle))};
}

/// `object` itself (empty `path`) or the object at `path` below it, with its header's address.
std::optional<Target> target(hid_t object, const std::string& path = {}) {
  std::optional<Target> t = checkable(object);
  if (!t) return std::nullopt;
  const auto info = object_info(object, path);
  if (!info) return std::nullopt;
  t->header = info->address;
  return t;
}

/// True if HDF5 1.10's link message decoder would reject the message `d` of `size` bytes, or
/// the message does not hold what its fields claim.
bool link_message_is_damaged(const unsigned char* d, std::size_t size, const Sizes& sizes) {
  if (size < 2 || d[0] != 1 || (d[1] & ~0x1Fu) != 0) return true;  // version 1, known flags
  const unsigned flags = d[1];
  std::size_t at = 2;
  unsigned link_type = 0;  // hard
  if ((flags & 0x08) != 0) link_type = at < size ? d[at++] : 256;
  if ((flags & 0x04) != 0) at += 8;                                     // creation order
  if ((flags & 0x10) != 0 && (at >= size || d[at++] > 1)) return true;  // ASCII or UTF-8
  const std::size_t length_size = std::size_t{1} << (flags & 0x03);
  if (at + length_size > size) return true;
  const std::uint64_t name_length = little_endian(d + at, length_size);
  at += length_size;
  if (name_length == 0 || name_length > size - at) return true;
  at += static_cast<std::size_t>(name_length);
  if (link_type == 0) return at + sizes.address > size;
  if (link_type == 1 || link_type >= 64) {  // soft, external or user-defined
    if (at + 2 > size) return true;
    const std::size_t value_length = little_endian(d + at, 2);
    const std::size_t least = link_type == 1 ? 1 : (link_type == 64 ? 3 : 0);
    return value_length < least || value_length > size - at - 2;
  }
  return true;  // types 2 to 63 are undefined
}

}  // namespace

void require_safe_string_attribute(hid_t object, const std::string& name, std::size_t count) {
  if constexpr (!hdf5_follows_string_ids_and_links_unchecked) return;
  const std::optional<Target> t = target(object);
  if (!t) return;
  if (const auto value = attribute_value_address(t->file, t->sizes, t->header, name)) {
    check_values(object, "@" + name, t->file, t->sizes, *value, count);
  }
}

void require_safe_string_dataset(hid_t dataset, std::size_t count) {
  if constexpr (!hdf5_follows_string_ids_and_links_unchecked) return;
  const std::optional<Target> t = checkable(dataset);
  if (!t) return;
  const haddr_t value = H5Dget_offset(dataset);  // contiguous storage only
  if (value != HADDR_UNDEF) check_values(dataset, "", t->file, t->sizes, value, count);
}

void require_readable_link_messages(hid_t group) {
  if constexpr (!hdf5_follows_string_ids_and_links_unchecked) return;
  const std::optional<Target> t = target(group);
  if (!t) return;
  const bool damaged = find_message(
      t->file, t->sizes, t->header,
      [&](unsigned type, const unsigned char* d, std::size_t size, std::uint64_t) {
        return type == 0x06 && link_message_is_damaged(d, size, t->sizes);  // link messages
      });
  if (damaged) {
    fail(group, "expected a group whose links HDF5 can read, found a damaged link message");
  }
}

void require_safe_virtual_layout(hid_t loc, const std::string& path) {
  const std::optional<Target> t = target(loc, path);
  if (!t) return;
  const Sizes& sizes = t->sizes;
  std::optional<std::pair<std::uint64_t, unsigned>> mappings;  // heap collection and index
  find_message(t->file, sizes, t->header,
               [&](unsigned type, const unsigned char* d, std::size_t size, std::uint64_t) {
                 // Layout message version 4, class 3 (virtual): the mappings' heap ID.
                 if (type != 0x08 || size < 2 + sizes.address + 4 || d[0] != 4 || d[1] != 3) {
                   return false;
                 }
                 mappings.emplace(little_endian(d + 2, sizes.address),
                                  static_cast<unsigned>(little_endian(d + 2 + sizes.address, 4)));
                 return true;
               });
  if (!mappings || mappings->first == 0) return;
  const auto object = heap_object(t->file, sizes, mappings->first, mappings->second);
  if (const auto* problem = std::get_if<std::string>(&object)) {
    fail(loc, path,
         "expected a virtual dataset whose mappings can be read, found them in " + *problem +
             " (damaged)");
  }
  const HeapObject block = std::get<HeapObject>(object);
  constexpr std::uint64_t max_block = std::uint64_t{1} << 26;  // far above any gran view's
  const auto bytes = block.size >= 4 && block.size <= max_block
                         ? t->file.read(block.address, static_cast<std::size_t>(block.size))
                         : std::nullopt;
  if (!bytes || H5_checksum_metadata(bytes->data(), bytes->size() - 4, 0) !=
                    little_endian(bytes->data() + bytes->size() - 4, 4)) {
    fail(loc, path,
         "expected a virtual dataset whose mappings match their checksum, found them damaged");
  }
}

}  // namespace gran::formats::detail
