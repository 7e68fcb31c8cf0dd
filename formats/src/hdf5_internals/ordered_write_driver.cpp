// The ordered-write file driver (ordered_write_driver.hpp): HDF5's sec2 driver underneath, with
// the writes of each flush held back and put on disk in a crash-safe order.
//
// Why: HDF5 flushes its metadata cache in address order. When a chunk index (version-1 B-tree)
// node splits, the node and its parent are rewritten in place while the new sibling, which
// takes over some of their entries, lies at the end of the file; in address order the parent
// reaches the disk first, and the superblock, which records how far the file extends, last. A
// process killed inside that flush leaves entries that point past the end of the file or into
// space never written. Here the new blocks go first, then the superblock, then the rewritten
// index nodes from the root down, so that at every moment the file on disk is one that HDF5's
// own readers can walk, with every entry that was there after the last flush.
//
// Relies on HDF5 internals; verified on HDF5 1.10.8 and 1.14.5 (data-schema/on-disk.md).

#include "ordered_write_driver.hpp"

#include <H5FDsec2.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <iterator>
#include <map>
#include <memory>
#include <mutex>
#include <set>
#include <string>
#include <vector>

#include "driver_api.hpp"

namespace gran::formats::detail {
namespace {

struct Block {
  H5FD_mem_t type;
  std::vector<unsigned char> bytes;
  [[nodiscard]] haddr_t end(haddr_t start) const { return start + bytes.size(); }
};

/// The first failed write of each file opened with the driver, by the name it was opened with
/// (ordered_write_failure). An entry is reset when a file of that name is opened again.
class FailureRegistry {
 public:
  void opened(const std::string& name) {
    const std::lock_guard lock(mutex_);
    errors_[name] = 0;
  }
  void failed(const std::string& name, int error) {
    const std::lock_guard lock(mutex_);
    int& slot = errors_[name];
    if (slot == 0) slot = error;
  }
  [[nodiscard]] int error_of(const std::string& name) const {
    const std::lock_guard lock(mutex_);
    const auto it = errors_.find(name);
    return it == errors_.end() ? 0 : it->second;
  }

 private:
  mutable std::mutex mutex_;
  std::map<std::string, int> errors_;
};

FailureRegistry& failures() {
  static FailureRegistry registry;
  return registry;
}

/// Names of open files whose next object header starts a page (ordered_write_start_page).
class PageRequests {
 public:
  void request(const std::string& name) {
    const std::lock_guard lock(mutex_);
    names_.insert(name);
  }
  /// True once per request for `name`.
  bool take(const std::string& name) {
    const std::lock_guard lock(mutex_);
    return names_.erase(name) > 0;
  }

 private:
  std::mutex mutex_;
  std::set<std::string> names_;
};

PageRequests& page_requests() {
  static PageRequests requests;
  return requests;
}

/// Size of the kernel's page-cache pages (x86-64 and most other Linux hosts).
constexpr haddr_t page_size = 4096;

/// Writes held since the last flush, by address, and the file they will go to.
struct Held {
  H5FD_t* disk = nullptr;           ///< the sec2 file underneath
  std::string name;                 ///< as opened (the key of failures())
  haddr_t flushed_end = 0;          ///< end of the file on disk after the last flush
  std::map<haddr_t, Block> blocks;  ///< never overlapping
  /// Set by the first write the system refuses: from then on nothing more reaches the disk
  /// (see ordered_write_failure).
  bool failed = false;

  void hold(H5FD_mem_t type, haddr_t addr, const unsigned char* data, std::size_t size);
  void lay_over(haddr_t addr, std::size_t size, unsigned char* buffer) const;
  [[nodiscard]] haddr_t end() const;
  herr_t put_on_disk(hid_t dxpl);
};

/// HDF5 requires the driver's file struct to begin with H5FD_t; everything else is behind a
/// pointer so that the struct stays plain.
struct OrderedFile {
  H5FD_t base;
  Held* held;
};

Held& held_of(const H5FD_t* file) {
  return *reinterpret_cast<const OrderedFile*>(file)->held;
}

void Held::hold(H5FD_mem_t type, haddr_t addr, const unsigned char* data, std::size_t size) {
  const haddr_t stop = addr + size;
  auto first = blocks.lower_bound(addr);
  if (first != blocks.begin() && std::prev(first)->second.end(std::prev(first)->first) > addr) {
    --first;
  }
  if (first != blocks.end() && first->first == addr && first->second.bytes.size() == size) {
    first->second.type = type;  // the same block written again (the usual case)
    std::memcpy(first->second.bytes.data(), data, size);
    return;
  }
  // A write that overlaps held blocks otherwise: merge them with it into one block.
  auto last = first;
  haddr_t low = addr;
  haddr_t high = stop;
  for (; last != blocks.end() && last->first < stop; ++last) {
    low = std::min(low, last->first);
    high = std::max(high, last->second.end(last->first));
  }
  Block merged{type, std::vector<unsigned char>(high - low)};
  for (auto it = first; it != last; ++it) {
    std::copy(it->second.bytes.begin(), it->second.bytes.end(),
              merged.bytes.begin() + static_cast<std::ptrdiff_t>(it->first - low));
  }
  std::memcpy(merged.bytes.data() + (addr - low), data, size);
  blocks.erase(first, last);
  blocks.emplace(low, std::move(merged));
}

void Held::lay_over(haddr_t addr, std::size_t size, unsigned char* buffer) const {
  const haddr_t stop = addr + size;
  auto it = blocks.lower_bound(addr);
  if (it != blocks.begin() && std::prev(it)->second.end(std::prev(it)->first) > addr) --it;
  for (; it != blocks.end() && it->first < stop; ++it) {
    const haddr_t from = std::max(addr, it->first);
    const haddr_t to = std::min(stop, it->second.end(it->first));
    std::memcpy(buffer + (from - addr), it->second.bytes.data() + (from - it->first), to - from);
  }
}

haddr_t Held::end() const {
  if (blocks.empty()) return 0;
  const auto& [addr, block] = *blocks.rbegin();
  return block.end(addr);
}

/// The level of a version-1 B-tree node ("TREE", type, level, ...), or -1 for anything else.
int btree_level(const Block& block) {
  if (block.type != H5FD_MEM_BTREE || block.bytes.size() < 8) return -1;
  if (std::memcmp(block.bytes.data(), "TREE", 4) != 0) return -1;
  return block.bytes[5];
}

/// Rank of a held block in the write order (see the header): lower goes first.
int rank_of(haddr_t addr, const Block& block, haddr_t flushed_end) {
  if (addr >= flushed_end) return 0;
  if (block.type == H5FD_MEM_SUPER) return 1;
  const int level = btree_level(block);
  if (level >= 0) return 2 + (255 - level);  // the root's level first
  return 2 + 256;
}

herr_t Held::put_on_disk(hid_t dxpl) {
  std::vector<std::pair<int, decltype(blocks)::const_iterator>> order;
  order.reserve(blocks.size());
  for (auto it = blocks.cbegin(); it != blocks.cend(); ++it) {
    order.emplace_back(rank_of(it->first, it->second, flushed_end), it);
  }
  // Stable: within a rank, address order, as HDF5 itself writes.
  std::stable_sort(order.begin(), order.end(),
                   [](const auto& a, const auto& b) { return a.first < b.first; });
  std::vector<unsigned char> page;
  for (std::size_t k = 0; k < order.size(); ++k) {
    const auto& [rank, it] = order[k];
    haddr_t addr = it->first;
    const unsigned char* bytes = it->second.bytes.data();
    std::size_t size = it->second.bytes.size();
    // Object headers rewritten in place within one page go in one write, which a SIGKILL
    // cannot cut: the extents they hold change together (the writer keeps position's and
    // step's headers in one page, data-schema/on-disk.md). The bytes between them are the
    // file's as written so far, with any held block laid over.
    const auto page_of = [](haddr_t a) { return a / page_size; };
    if (it->second.type == H5FD_MEM_OHDR && rank == 2 + 256) {
      std::size_t last = k;
      while (last + 1 < order.size() && order[last + 1].first == rank &&
             order[last + 1].second->second.type == H5FD_MEM_OHDR &&
             page_of(order[last + 1].second->first) == page_of(addr) &&
             page_of(order[last + 1].second->second.end(order[last + 1].second->first) - 1) ==
                 page_of(addr)) {
        ++last;
      }
      if (last > k && page_of(it->second.end(addr) - 1) == page_of(addr)) {
        const haddr_t stop = order[last].second->second.end(order[last].second->first);
        page.assign(stop - addr, 0);
        if (H5FDread(disk, H5FD_MEM_OHDR, dxpl, addr, page.size(), page.data()) < 0) {
          std::fill(page.begin(), page.end(), 0);
        }
        lay_over(addr, page.size(), page.data());
        bytes = page.data();
        size = page.size();
        k = last;
      }
    }
    errno = 0;
    if (H5FDwrite(disk, it->second.type, dxpl, addr, size, bytes) < 0) {
      // The file on disk is what this order had written so far, which is consistent (the
      // header); writing anything more, at this flush or a later one, could break that.
      failed = true;
      failures().failed(name, errno != 0 ? errno : EIO);
      return -1;
    }
  }
  blocks.clear();
  flushed_end = std::max(flushed_end, H5FDget_eof(disk, H5FD_MEM_DEFAULT));
  return 0;
}

// --- the driver's callbacks --------------------------------------------------------------------

H5FD_t* open_ordered(const char* name, unsigned flags, hid_t /*fapl*/, haddr_t maxaddr) {
  const hid_t sec2 = H5Pcreate(H5P_FILE_ACCESS);
  if (sec2 < 0) return nullptr;
  H5Pset_fapl_sec2(sec2);
  H5FD_t* disk = H5FDopen(name, flags, sec2, maxaddr);
  H5Pclose(sec2);
  if (disk == nullptr) return nullptr;
  auto held = std::make_unique<Held>();
  held->disk = disk;
  held->name = name;
  held->flushed_end = H5FDget_eof(disk, H5FD_MEM_DEFAULT);
  failures().opened(held->name);
  auto* file = new OrderedFile{};
  file->held = held.release();
  return &file->base;
}

herr_t close_ordered(H5FD_t* file) {
  // Always succeeds once the driver's state is freed, and records a failure instead: HDF5 keeps
  // the identifier of a file whose close failed and closes it again at exit, through this
  // freed state.
  Held* held = &held_of(file);
  if (!held->failed && !held->blocks.empty()) (void)held->put_on_disk(H5P_DEFAULT);
  errno = 0;
  if (H5FDclose(held->disk) < 0) failures().failed(held->name, errno != 0 ? errno : EIO);
  delete held;
  delete reinterpret_cast<OrderedFile*>(file);
  return 0;
}

int compare_ordered(const H5FD_t* a, const H5FD_t* b) {
  return H5FDcmp(held_of(a).disk, held_of(b).disk);
}

herr_t query_ordered(const H5FD_t* /*file*/, unsigned long* flags) {
  // No metadata accumulation or aggregation: every metadata block reaches the driver as its own
  // write, with its type, so that put_on_disk can order it. The SWMR flag only unlocks
  // H5Fincrement_filesize (used by --resume); gran never opens a file for SWMR writing.
  *flags = H5FD_FEAT_DATA_SIEVE | H5FD_FEAT_SUPPORTS_SWMR_IO;
  return 0;
}

haddr_t alloc_ordered(H5FD_t* file, H5FD_mem_t type, hid_t /*dxpl*/, hsize_t size) {
  // A SIGKILL can cut a write only where it crosses from one page to the next (the kernel
  // checks for a fatal signal before copying each page). Index nodes and object headers are
  // rewritten in place at every frame, and one torn there (a node's count grown over an entry
  // not yet written, half of an extent) can lose committed frames: they are placed so that
  // they do not cross a page boundary, which makes each rewrite a single-page copy. The
  // skipped bytes are never referred to (no free-space tracking).
  H5FD_t* disk = held_of(file).disk;
  haddr_t addr = H5FDget_eoa(disk, type);
  if (addr == HADDR_UNDEF) return HADDR_UNDEF;
  const bool rewritten_in_place = type == H5FD_MEM_BTREE || type == H5FD_MEM_OHDR;
  if (rewritten_in_place && size > 0 && size <= page_size &&
      addr / page_size != (addr + size - 1) / page_size) {
    addr = (addr / page_size + 1) * page_size;
  }
  if (type == H5FD_MEM_OHDR && page_requests().take(held_of(file).name) && addr % page_size != 0) {
    addr = (addr / page_size + 1) * page_size;
  }
  if (H5FDset_eoa(disk, type, addr + size) < 0) return HADDR_UNDEF;
  return addr;
}

herr_t free_ordered(H5FD_t*, H5FD_mem_t, hid_t, haddr_t, hsize_t) {
  return 0;  // never shrink the end of allocation over space the file on disk may refer to
}

haddr_t get_eoa_ordered(const H5FD_t* file, H5FD_mem_t type) {
  return H5FDget_eoa(held_of(file).disk, type);
}

herr_t set_eoa_ordered(H5FD_t* file, H5FD_mem_t type, haddr_t addr) {
  return H5FDset_eoa(held_of(file).disk, type, addr);
}

haddr_t get_eof_ordered(const H5FD_t* file, H5FD_mem_t type) {
  const Held& held = held_of(file);
  return std::max(H5FDget_eof(held.disk, type), held.end());
}

herr_t get_handle_ordered(H5FD_t* file, hid_t fapl, void** handle) {
  return H5FDget_vfd_handle(held_of(file).disk, fapl, handle);
}

herr_t read_ordered(H5FD_t* file, H5FD_mem_t type, hid_t dxpl, haddr_t addr, size_t size,
                    void* buffer) {
  const Held& held = held_of(file);
  if (H5FDread(held.disk, type, dxpl, addr, size, buffer) < 0) return -1;
  held.lay_over(addr, size, static_cast<unsigned char*>(buffer));
  return 0;
}

herr_t write_ordered(H5FD_t* file, H5FD_mem_t type, hid_t /*dxpl*/, haddr_t addr, size_t size,
                     const void* buffer) {
  held_of(file).hold(type, addr, static_cast<const unsigned char*>(buffer), size);
  return 0;
}

herr_t flush_ordered(H5FD_t* file, hid_t dxpl, hbool_t closing) {
  Held& held = held_of(file);
  // After a failed write the held blocks stay in memory (HDF5 may read them back) and never
  // reach the disk; success, so that HDF5 can close the file (ordered_write_failure).
  if (held.failed) return 0;
  if (held.put_on_disk(dxpl) < 0) return -1;
  return H5FDflush(held.disk, dxpl, closing);
}

herr_t truncate_ordered(H5FD_t* file, hid_t dxpl, hbool_t closing) {
  Held& held = held_of(file);
  if (held.failed) return 0;
  if (held.put_on_disk(dxpl) < 0) return -1;
  if (H5FDtruncate(held.disk, dxpl, closing) < 0) return -1;
  held.flushed_end = H5FDget_eof(held.disk, H5FD_MEM_DEFAULT);
  return 0;
}

herr_t lock_ordered(H5FD_t* file, hbool_t rw) {
  return H5FDlock(held_of(file).disk, rw);
}

herr_t unlock_ordered(H5FD_t* file) {
  return H5FDunlock(held_of(file).disk);
}

// Every field named, so that each version's compiler checks the whole class; null: the
// library's default (no driver info block or properties of its own).
const H5FD_class_t ordered_class = {
#if H5_VERSION_GE(1, 14, 0)
    .version = H5FD_CLASS_VERSION,
    .value = ordered_write_driver_value,
#endif
    .name = "gran_ordered_sec2",
    .maxaddr = (static_cast<haddr_t>(1) << 63) - 1,  // as sec2: the largest off_t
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
    .open = open_ordered,
    .close = close_ordered,
    .cmp = compare_ordered,
    .query = query_ordered,
    .get_type_map = nullptr,
    .alloc = alloc_ordered,
    .free = free_ordered,
    .get_eoa = get_eoa_ordered,
    .set_eoa = set_eoa_ordered,
    .get_eof = get_eof_ordered,
    .get_handle = get_handle_ordered,
    .read = read_ordered,
    .write = write_ordered,
#if H5_VERSION_GE(1, 14, 0)
    // Null: HDF5 hands vectors and selections to read and write one block at a time, so
    // every write is held and ordered like any other.
    .read_vector = nullptr,
    .write_vector = nullptr,
    .read_selection = nullptr,
    .write_selection = nullptr,
#endif
    .flush = flush_ordered,
    .truncate = truncate_ordered,
    .lock = lock_ordered,
    .unlock = unlock_ordered,
#if H5_VERSION_GE(1, 14, 0)
    .del = nullptr,
    .ctl = nullptr,
#endif
    .fl_map = H5FD_FLMAP_DICHOTOMY,
};

}  // namespace

void use_ordered_write_driver(hid_t file_access) {
  static const hid_t driver = H5FDregister(&ordered_class);
  H5Pset_driver(file_access, driver, nullptr);
}

int ordered_write_failure(const std::string& name) {
  return failures().error_of(name);
}

void ordered_write_start_page(const std::string& name) {
  page_requests().request(name);
}

}  // namespace gran::formats::detail
