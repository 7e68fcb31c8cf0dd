// Private to gran::formats: the HDF5 file driver readers open files with (declared in
// hdf5_io.hpp).
//
// HDF5 checks a metadata read against the end of the file as `address + size`, which wraps for
// the addresses just below 2^64 that a damaged "undefined address" (every bit set) becomes when
// one of its low bits is cleared; its metadata accumulator then copies from outside its buffer
// (a crash). This driver reads like the default one (sec2: pread, file locks with flock), but
// offers HDF5 no metadata accumulator and refuses every read that does not lie inside the
// file's address space, so HDF5 reports such a file as one it cannot read.
//
// It also walks every global heap collection (where variable-length strings live) before HDF5
// does: HDF5 1.10 steps from object to object by each object's recorded size and never
// returns if a damaged size makes a step of zero bytes, or reads past the collection if a
// size overruns it. A collection whose objects do not tile it is refused.
//
// Relies on HDF5 internals; verified on HDF5 1.10.8 and 1.14.5 (data-schema/on-disk.md).

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdint>
#include <cstring>
#include <limits>
#include <mutex>

#include "driver_api.hpp"
#include "hdf5_io.hpp"

namespace gran::formats::detail {
namespace {

struct CheckedFile {
  H5FD_t base;  // first member: HDF5 hands the driver this part only
  int fd = -1;
  dev_t device = 0;
  ino_t inode = 0;
  haddr_t eoa = 0;
  haddr_t eof = 0;
  std::size_t length_size = 8;   // the superblock's "size of lengths", learned when it is read
  haddr_t collection_begin = 0;  // the last collection walked, so that HDF5's read of a large
  haddr_t collection_end = 0;    // collection's tail (a second read) is not taken for another
};

constexpr haddr_t max_address = static_cast<haddr_t>(std::numeric_limits<off_t>::max());

CheckedFile* checked(H5FD_t* file) {
  return reinterpret_cast<CheckedFile*>(file);
}
const CheckedFile* checked(const H5FD_t* file) {
  return reinterpret_cast<const CheckedFile*>(file);
}

H5FD_t* open_checked(const char* name, unsigned flags, hid_t, haddr_t) {
  if ((flags & (H5F_ACC_RDWR | H5F_ACC_TRUNC | H5F_ACC_CREAT | H5F_ACC_EXCL)) != 0) {
    return nullptr;  // readers only
  }
  const int fd = ::open(name, O_RDONLY);
  if (fd < 0) return nullptr;
  struct stat info {};
  if (fstat(fd, &info) != 0) {
    ::close(fd);
    return nullptr;
  }
  auto* file = new CheckedFile{};
  file->fd = fd;
  file->device = info.st_dev;
  file->inode = info.st_ino;
  file->eof = static_cast<haddr_t>(info.st_size);
  return &file->base;
}

herr_t close_checked(H5FD_t* base) {
  CheckedFile* file = checked(base);
  const int status = ::close(file->fd);
  delete file;
  return status == 0 ? 0 : -1;
}

int compare_checked(const H5FD_t* a, const H5FD_t* b) {
  const CheckedFile* x = checked(a);
  const CheckedFile* y = checked(b);
  if (x->device != y->device) return x->device < y->device ? -1 : 1;
  if (x->inode != y->inode) return x->inode < y->inode ? -1 : 1;
  return 0;
}

herr_t query_checked(const H5FD_t*, unsigned long* flags) {
  // Sieve buffers for raw data, reads of SWMR files; no metadata accumulator.
  if (flags != nullptr) {
    *flags = H5FD_FEAT_DATA_SIEVE | H5FD_FEAT_SUPPORTS_SWMR_IO | H5FD_FEAT_POSIX_COMPAT_HANDLE;
  }
  return 0;
}

haddr_t get_eoa_checked(const H5FD_t* file, H5FD_mem_t) {
  return checked(file)->eoa;
}

herr_t set_eoa_checked(H5FD_t* file, H5FD_mem_t, haddr_t address) {
  if (address > max_address) return -1;
  checked(file)->eoa = address;
  return 0;
}

haddr_t get_eof_checked(const H5FD_t* file, H5FD_mem_t) {
  return checked(file)->eof;
}

herr_t get_handle_checked(H5FD_t* file, hid_t, void** handle) {
  *handle = &checked(file)->fd;
  return 0;
}

/// Reads [address, address + size) into `out`, zeros past the end of the file (as the default
/// driver does). False on an I/O error.
bool read_range(int fd, haddr_t address, std::size_t size, unsigned char* out) {
  while (size > 0) {
    const std::size_t piece = std::min<std::size_t>(size, std::size_t{1} << 30);
    const ssize_t got = pread(fd, out, piece, static_cast<off_t>(address));
    if (got < 0 && errno == EINTR) continue;
    if (got < 0) return false;
    if (got == 0) {
      std::memset(out, 0, size);
      return true;
    }
    const auto n = static_cast<std::size_t>(got);
    out += n;
    size -= n;
    address += n;
  }
  return true;
}

std::uint64_t decode_length(const unsigned char* p, std::size_t length_size) {
  std::uint64_t value = 0;
  for (std::size_t k = length_size; k-- > 0;) value = (value << 8) | p[k];
  return value;
}

/// Remembers the size of lengths from a superblock HDF5 reads (byte 14 of versions 0 and 1,
/// byte 10 of versions 2 and 3, after the 8-byte signature).
void learn_length_size(CheckedFile& file, const unsigned char* block, std::size_t size) {
  static constexpr unsigned char signature[8] = {0x89, 'H', 'D', 'F', '\r', '\n', 0x1a, '\n'};
  if (size < 16 || std::memcmp(block, signature, 8) != 0) return;
  const std::size_t length_size = block[8] < 2 ? block[14] : block[10];
  if (length_size == 2 || length_size == 4 || length_size == 8) file.length_size = length_size;
}

/// True if the global heap collection at `address` (its first bytes in `head`) can be walked as
/// HDF5 walks it: every object's step is positive and stays inside the collection. Only the
/// object headers are read, so a damaged collection size costs no allocation.
bool collection_walks(CheckedFile& file, haddr_t address, const unsigned char* head,
                      std::size_t size) {
  const std::size_t length_size = file.length_size;
  const std::size_t header_size = 8 + length_size;  // "GCOL", version, 3 reserved, size
  if (size < header_size) return true;  // HDF5 reads the header first; wait for the rest
  const std::uint64_t collection_size = decode_length(head + 8, length_size);
  if (collection_size < header_size || collection_size > file.eof ||
      address > file.eof - collection_size) {
    return false;
  }
  const std::size_t object_header = 8 + length_size;  // index, references, reserved, size
  unsigned char bytes[16];
  // A damaged size can claim the rest of the file: at most this many objects are walked (a
  // collection of HDF5's usual 4 KiB holds at most 256), and a longer walk is refused.
  constexpr int max_objects = 1 << 16;
  std::uint64_t at = header_size;
  for (int objects = 0; at < collection_size; ++objects) {
    if (objects == max_objects) return false;
    const std::uint64_t left = collection_size - at;
    if (left < object_header) break;  // too small for an object: free space, as HDF5 takes it
    if (!read_range(file.fd, address + at, object_header, bytes)) return false;
    const unsigned index = bytes[0] | (unsigned{bytes[1]} << 8);
    const std::uint64_t object_size = decode_length(bytes + 8, length_size);
    if (object_size > left) return false;
    // Objects other than the free space (index 0) are padded to 8 bytes after their header.
    const std::uint64_t step =
        index == 0 ? object_size : object_header + ((object_size + 7) / 8) * 8;
    if (step == 0 || step > left) return false;
    at += step;
  }
  file.collection_begin = address;
  file.collection_end = address + collection_size;
  return true;
}

/// Checks what HDF5 is about to decode from a block it read: learns the superblock's sizes and
/// refuses a global heap collection it would loop in or overrun.
bool block_is_safe(CheckedFile& file, H5FD_mem_t type, haddr_t address, const unsigned char* block,
                   std::size_t size) {
  if (type == H5FD_MEM_SUPER) learn_length_size(file, block, size);
  // HDF5 reads global heap collections as raw data (H5F_block_read maps the type), so a
  // collection is recognised by its signature, version 1 and zero reserved bytes.
  static constexpr unsigned char collection_signature[8] = {'G', 'C', 'O', 'L', 1, 0, 0, 0};
  if (type != H5FD_MEM_DRAW || size < 8 || std::memcmp(block, collection_signature, 8) != 0) {
    return true;
  }
  if (address > file.collection_begin && address < file.collection_end) return true;
  return collection_walks(file, address, block, size);
}

herr_t read_checked(H5FD_t* base, H5FD_mem_t type, hid_t, haddr_t address, size_t size,
                    void* buffer) {
  if (address == HADDR_UNDEF || address > max_address || size > max_address - address) {
    return -1;
  }
  CheckedFile& file = *checked(base);
  auto* out = static_cast<unsigned char*>(buffer);
  if (!read_range(file.fd, address, size, out)) return -1;
  return block_is_safe(file, type, address, out, size) ? 0 : -1;
}

herr_t write_checked(H5FD_t*, H5FD_mem_t, hid_t, haddr_t, size_t, const void*) {
  return -1;
}

herr_t lock_checked(H5FD_t* file, hbool_t rw) {
  if (flock(checked(file)->fd, (rw ? LOCK_EX : LOCK_SH) | LOCK_NB) == 0) return 0;
  return errno == ENOSYS ? 0 : -1;  // a file system without locks: read unlocked, as sec2 can
}

herr_t unlock_checked(H5FD_t* file) {
  if (flock(checked(file)->fd, LOCK_UN) == 0) return 0;
  return errno == ENOSYS ? 0 : -1;
}

// Every field named, so that each version's compiler checks the whole class; null: not
// needed by a read-only driver with no driver info block or properties of its own.
const H5FD_class_t checked_class = {
#if H5_VERSION_GE(1, 14, 0)
    .version = H5FD_CLASS_VERSION,
    .value = checked_read_driver_value,
#endif
    .name = "gran_checked_read",
    .maxaddr = max_address,
    .fc_degree = H5F_CLOSE_WEAK,
    .terminate = nullptr,
    .sb_size = nullptr,
    .sb_encode = nullptr,
    .sb_decode = nullptr,
    .fapl_size = 0,
    .fapl_get = nullptr,
    .fapl_copy = nullptr,
    .fapl_free = nullptr,
    .dxpl_size = 0,
    .dxpl_copy = nullptr,
    .dxpl_free = nullptr,
    .open = open_checked,
    .close = close_checked,
    .cmp = compare_checked,
    .query = query_checked,
    .get_type_map = nullptr,
    .alloc = nullptr,
    .free = nullptr,
    .get_eoa = get_eoa_checked,
    .set_eoa = set_eoa_checked,
    .get_eof = get_eof_checked,
    .get_handle = get_handle_checked,
    .read = read_checked,
    .write = write_checked,
#if H5_VERSION_GE(1, 14, 0)
    .read_vector = nullptr,  // HDF5 then reads the vector one block at a time, through read
    .write_vector = nullptr,
    .read_selection = nullptr,
    .write_selection = nullptr,
#endif
    .flush = nullptr,
    .truncate = nullptr,
    .lock = lock_checked,
    .unlock = unlock_checked,
#if H5_VERSION_GE(1, 14, 0)
    .del = nullptr,
    .ctl = nullptr,
#endif
    .fl_map = H5FD_FLMAP_DICHOTOMY,
};
}  // namespace

hid_t checked_read_driver() {
  // Registered again if the HDF5 library was closed and reopened since (its ids are then gone).
  static std::mutex mutex;
  static hid_t id = H5I_INVALID_HID;
  const std::lock_guard<std::mutex> lock(mutex);
  if (id < 0 || H5Iis_valid(id) <= 0) id = H5FDregister(&checked_class);
  return id;
}

}  // namespace gran::formats::detail
