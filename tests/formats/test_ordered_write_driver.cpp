// The ordered-write driver, checked the way a SIGKILL would: every pwrite and ftruncate the
// process makes is recorded, and after every prefix of them (a kill between two writes) the
// file as it would be on disk is rebuilt and opened with HDF5's default driver. Every row that
// was committed (its extent grown and flushed) before the write must read back exactly.
//
// The file has the layout's hard cases in small: chunk-index nodes of 4 entries (istore_k 2),
// so that leaf, inner and root splits happen every few rows, one-row chunks appended past the
// extent as gran's writer does, and a multi-row compressed chunk rewritten at a growing size.
// With HDF5's own write order (the sec2 driver) the same check must find a torn split, or it
// would prove nothing. Index nodes and object headers, rewritten in place, must each lie
// inside one page, where a kill cannot cut a write.

#include <dlfcn.h>
#include <gtest/gtest.h>
#include <hdf5.h>
#include <sys/types.h>
#include <zlib.h>

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <string>
#include <vector>

#include "../common/temp_dir.hpp"
#include "hdf5_io.hpp"
#include "ordered_write_driver.hpp"

namespace {

/// A pwrite (bytes at offset) or an ftruncate (size only) of the recorded process.
struct DiskEvent {
  off_t offset;
  std::vector<unsigned char> bytes;
  bool truncate;
};
std::vector<DiskEvent> events;
bool recording = false;

}  // namespace

// Interposed on libc for the whole test binary: HDF5's sec2 driver calls these.
extern "C" ssize_t pwrite(int fd, const void* data, size_t size, off_t offset) {
  using Real = ssize_t (*)(int, const void*, size_t, off_t);
  static const auto real = reinterpret_cast<Real>(dlsym(RTLD_NEXT, "pwrite"));
  const ssize_t written = real(fd, data, size, offset);
  if (recording && written > 0) {
    const auto* bytes = static_cast<const unsigned char*>(data);
    events.push_back({offset, {bytes, bytes + written}, false});
  }
  return written;
}

extern "C" int ftruncate(int fd, off_t length) {
  using Real = int (*)(int, off_t);
  static const auto real = reinterpret_cast<Real>(dlsym(RTLD_NEXT, "ftruncate"));
  const int status = real(fd, length);
  if (recording && status == 0) events.push_back({length, {}, true});
  return status;
}

namespace {

constexpr hsize_t row_width = 8;    // doubles per row of "rows"
constexpr hsize_t block_rows = 16;  // rows per chunk of "log", rewritten whole as it fills

double value(hsize_t row, hsize_t column) {
  return 1000.0 * static_cast<double>(row) + static_cast<double>(column) + 0.5;
}

/// What the writer had committed once a given number of disk events had happened.
struct Commit {
  std::size_t events;
  hsize_t rows;
};

/// Writes `total` rows the way gran's writer does (stage past the extent, flush, grow the
/// extent, flush) through the given file-access list, recording every disk event.
std::vector<Commit> write_file(const std::string& path, hid_t fapl, hsize_t total) {
  events.clear();
  recording = true;
  const hid_t fcpl = H5Pcreate(H5P_FILE_CREATE);
  H5Pset_istore_k(fcpl, 2);
  H5Pset_file_space_strategy(fcpl, H5F_FSPACE_STRATEGY_NONE, false, 1);
  const hid_t file = H5Fcreate(path.c_str(), H5F_ACC_TRUNC, fcpl, fapl);
  H5Pclose(fcpl);

  const auto series = [file](const char* name, hsize_t width, hsize_t chunk_rows, bool deflate) {
    const hsize_t dims[2] = {0, width}, max[2] = {H5S_UNLIMITED, width};
    const hsize_t chunk[2] = {chunk_rows, width};
    const hid_t space = H5Screate_simple(2, dims, max);
    const hid_t dcpl = H5Pcreate(H5P_DATASET_CREATE);
    H5Pset_chunk(dcpl, 2, chunk);
    if (deflate) H5Pset_deflate(dcpl, 4);
    const hid_t d = H5Dcreate2(file, name, H5T_IEEE_F64LE, space, H5P_DEFAULT, dcpl, H5P_DEFAULT);
    H5Pclose(dcpl);
    H5Sclose(space);
    // As gran's writer does: H5Dwrite_chunk needs the chunk index, which HDF5 creates with
    // the first chunk it writes itself. One row written and cut off again.
    const hsize_t one[2] = {1, width};
    const std::vector<double> zeros(width, 0.0);
    H5Dset_extent(d, one);
    H5Dwrite(d, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, zeros.data());
    H5Dset_extent(d, dims);
    return d;
  };
  const hid_t rows = series("rows", row_width, 1, false);
  const hid_t log = series("log", 1, block_rows, true);
  H5Fflush(file, H5F_SCOPE_GLOBAL);

  const hid_t dxpl = H5Pcreate(H5P_DATASET_XFER);
  H5Pset_btree_ratios(dxpl, 0.1, 0.5, 1.0);  // gran's: a rightmost split moves one entry
  std::vector<Commit> commits{{events.size(), 0}};
  std::vector<double> row(row_width), block(block_rows, 0.0);
  std::vector<unsigned char> compressed(compressBound(sizeof(double) * block_rows));
  for (hsize_t r = 0; r < total; ++r) {
    for (hsize_t c = 0; c < row_width; ++c) row[c] = value(r, c);
    const hsize_t at[2] = {r, 0};
    if (H5Dwrite_chunk(rows, dxpl, 0, at, sizeof(double) * row_width, row.data()) < 0) {
      ADD_FAILURE() << "row " << r << " of rows not written";
    }
    // The log's current chunk, rewritten whole with one more value: its compressed size
    // grows, so HDF5 moves it and frees the old space.
    block[r % block_rows] = value(r, 0);
    uLongf length = compressed.size();
    compress2(compressed.data(), &length, reinterpret_cast<const Bytef*>(block.data()),
              sizeof(double) * block_rows, 4);
    const hsize_t block_at[2] = {r - r % block_rows, 0};
    if (H5Dwrite_chunk(log, dxpl, 0, block_at, length, compressed.data()) < 0) {
      ADD_FAILURE() << "row " << r << " of log not written";
    }
    if (r % block_rows == block_rows - 1) std::fill(block.begin(), block.end(), 0.0);
    H5Fflush(file, H5F_SCOPE_GLOBAL);
    const hsize_t grown[2] = {r + 1, row_width}, grown_log[2] = {r + 1, 1};
    H5Dset_extent(rows, grown);
    H5Dset_extent(log, grown_log);
    H5Fflush(file, H5F_SCOPE_GLOBAL);
    commits.push_back({events.size(), r + 1});
  }
  H5Pclose(dxpl);
  H5Dclose(rows);
  H5Dclose(log);
  H5Fclose(file);
  recording = false;
  return commits;
}

/// The file as the first `count` disk events leave it.
std::vector<unsigned char> image_after(std::size_t count) {
  std::vector<unsigned char> bytes;
  for (std::size_t k = 0; k < count; ++k) {
    const DiskEvent& e = events[k];
    const auto end = static_cast<std::size_t>(e.offset) + e.bytes.size();
    if (e.truncate) {
      bytes.resize(static_cast<std::size_t>(e.offset));
    } else {
      if (bytes.size() < end) bytes.resize(end);
      std::copy(e.bytes.begin(), e.bytes.end(), bytes.begin() + e.offset);
    }
  }
  return bytes;
}

/// Whether HDF5's default driver reads the first `rows` rows of both datasets exactly.
bool reads_back(const std::string& path, hsize_t rows) {
  const hid_t file = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  if (file < 0) return false;
  bool ok = true;
  for (const auto& [name, width] : {std::pair{"rows", row_width}, std::pair{"log", hsize_t{1}}}) {
    const hid_t d = H5Dopen2(file, name, H5P_DEFAULT);
    const hid_t space = d < 0 ? -1 : H5Dget_space(d);
    hsize_t dims[2] = {0, 0};
    if (space < 0 || H5Sget_simple_extent_dims(space, dims, nullptr) != 2 || dims[0] < rows) {
      ok = false;
    } else if (rows > 0) {
      const hsize_t start[2] = {0, 0}, count[2] = {rows, width};
      H5Sselect_hyperslab(space, H5S_SELECT_SET, start, nullptr, count, nullptr);
      const hid_t memory = H5Screate_simple(2, count, nullptr);
      std::vector<double> data(rows * width);
      ok = H5Dread(d, H5T_NATIVE_DOUBLE, memory, space, H5P_DEFAULT, data.data()) >= 0;
      for (hsize_t r = 0; ok && r < rows; ++r) {
        for (hsize_t c = 0; c < width; ++c) ok = ok && data[r * width + c] == value(r, c);
      }
      H5Sclose(memory);
    }
    if (space >= 0) H5Sclose(space);
    if (d >= 0) H5Dclose(d);
  }
  H5Fclose(file);
  return ok;
}

/// Kill points (disk events after which the committed rows do not read back).
std::vector<std::size_t> torn_kill_points(const std::vector<Commit>& commits,
                                          const std::string& image_path) {
  std::vector<std::size_t> torn;
  for (std::size_t c = 1; c < commits.size(); ++c) {
    for (std::size_t k = commits[c - 1].events + 1; k <= commits[c].events; ++k) {
      const std::vector<unsigned char> bytes = image_after(k);
      std::ofstream(image_path, std::ios::binary | std::ios::trunc)
          .write(reinterpret_cast<const char*>(bytes.data()),
                 static_cast<std::streamsize>(bytes.size()));
      if (!reads_back(image_path, commits[c - 1].rows)) torn.push_back(k);
    }
  }
  return torn;
}

TEST(OrderedWriteDriver, AKillAfterAnyWriteKeepsEveryCommittedRow) {
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  gran::test_support::TempDir dir;
  // 40 rows: the index of "rows" splits its root at rows 5 and 14 and grows a third level.
  const hid_t fapl = H5Pcreate(H5P_FILE_ACCESS);
  gran::formats::detail::use_ordered_write_driver(fapl);
  const std::vector<Commit> commits = write_file((dir / "ordered.h5").string(), fapl, 40);
  H5Pclose(fapl);
  ASSERT_TRUE(reads_back((dir / "ordered.h5").string(), 40));
  const std::size_t kill_points = commits.back().events - commits.front().events;
  const std::vector<std::size_t> torn = torn_kill_points(commits, (dir / "image.h5").string());
  EXPECT_TRUE(torn.empty()) << torn.size() << " of " << kill_points
                            << " kill points lose committed rows, the first after event "
                            << torn.front();
}

/// Whether [offset, offset + size) lies inside one page of the kernel's page cache.
bool inside_one_page(haddr_t offset, haddr_t size) {
  constexpr haddr_t page = 4096;
  return size == 0 || offset / page == (offset + size - 1) / page;
}

/// The size of the object header of `name`, all its chunks (0 if HDF5 cannot say).
hsize_t header_bytes(hid_t file, const char* name) {
#if H5_VERSION_GE(1, 12, 0)
  H5O_native_info_t info;
  if (H5Oget_native_info_by_name(file, name, &info, H5O_NATIVE_INFO_HDR, H5P_DEFAULT) < 0) return 0;
#else
  H5O_info_t info;
  if (H5Oget_info_by_name2(file, name, &info, H5O_INFO_HDR, H5P_DEFAULT) < 0) return 0;
#endif
  return info.hdr.space.total;
}

TEST(OrderedWriteDriver, IndexNodesAndObjectHeadersDoNotCrossAPageBoundary) {
  // A SIGKILL can cut a write only between two pages, so blocks rewritten in place at every
  // row stay whole if each lies inside one page.
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  gran::test_support::TempDir dir;
  const std::string path = (dir / "ordered.h5").string();
  const hid_t fapl = H5Pcreate(H5P_FILE_ACCESS);
  gran::formats::detail::use_ordered_write_driver(fapl);
  write_file(path, fapl, 200);  // a file of several pages, with nodes at many addresses
  H5Pclose(fapl);
  std::size_t nodes = 0, crossing = 0;
  for (const DiskEvent& e : events) {
    if (e.truncate || e.bytes.size() < 4 || std::memcmp(e.bytes.data(), "TREE", 4) != 0) continue;
    ++nodes;
    if (!inside_one_page(static_cast<haddr_t>(e.offset), e.bytes.size())) ++crossing;
  }
  EXPECT_GT(nodes, 100U);
  EXPECT_EQ(crossing, 0U) << crossing << " of " << nodes << " index-node writes cross a page";
  const hid_t file = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  for (const char* name : {"rows", "log"}) {
    const auto info = gran::formats::detail::object_info(file, name);
    const hsize_t bytes = header_bytes(file, name);
    ASSERT_TRUE(info.has_value());
    ASSERT_GT(bytes, 0U);
    EXPECT_TRUE(inside_one_page(info->address, bytes))
        << "the object header of " << name << " crosses a page";
  }
  H5Fclose(file);
}

TEST(OrderedWriteDriver, HdfFivesOwnWriteOrderFailsTheSameCheck) {
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  gran::test_support::TempDir dir;
  const hid_t fapl = H5Pcreate(H5P_FILE_ACCESS);
  H5Pset_fapl_sec2(fapl);
  const std::vector<Commit> commits = write_file((dir / "sec2.h5").string(), fapl, 40);
  H5Pclose(fapl);
  ASSERT_TRUE(reads_back((dir / "sec2.h5").string(), 40));
  const std::vector<std::size_t> torn = torn_kill_points(commits, (dir / "image.h5").string());
  EXPECT_FALSE(torn.empty());
  std::printf("HDF5 order: %zu of %zu kill points lose committed rows\n", torn.size(),
              commits.back().events - commits.front().events);
}

}  // namespace
