// RowAppender (formats/src/row_appender.cpp) on a compressed dataset of multi-row chunks, as
// h5repack makes of a gran file: every rewrite of a chunk that gains a row must go to new space.
// HDF5 rewrites a chunk in place when its size is unchanged, and a SIGKILL can cut that write
// at a page boundary; a compressed chunk half old, half new fails to inflate, taking its
// committed rows with it.

#include <gtest/gtest.h>
#include <hdf5.h>

#include <set>
#include <string>
#include <vector>

#include "../common/temp_dir.hpp"
#include "hdf5_handles.hpp"
#include "ordered_write_driver.hpp"
#include "row_appender.hpp"

namespace {

using gran::formats::detail::Handle;
using gran::formats::detail::RowAppender;

constexpr hsize_t chunk_rows = 64;

/// An empty, extendible series of doubles with chunks of `chunk_rows` rows, shuffle + deflate.
Handle compressed_series(hid_t file) {
  const hsize_t dims = 0, max = H5S_UNLIMITED;
  const hid_t space = H5Screate_simple(1, &dims, &max);
  const hid_t dcpl = H5Pcreate(H5P_DATASET_CREATE);
  H5Pset_chunk(dcpl, 1, &chunk_rows);
  H5Pset_shuffle(dcpl);
  H5Pset_deflate(dcpl, 4);
  const hid_t d = H5Dcreate2(file, "time", H5T_IEEE_F64LE, space, H5P_DEFAULT, dcpl, H5P_DEFAULT);
  H5Pclose(dcpl);
  H5Sclose(space);
  return Handle(d, H5Dclose);
}

/// The file address of the chunk holding row 0.
haddr_t first_chunk_address(hid_t dataset) {
  const hsize_t origin = 0;
  unsigned mask = 0;
  haddr_t address = HADDR_UNDEF;
  hsize_t size = 0;
  if (H5Dget_chunk_info_by_coord(dataset, &origin, &mask, &address, &size) < 0) return HADDR_UNDEF;
  return address;
}

TEST(RowAppender, ACompressedMultiRowChunkIsNeverRewrittenInPlace) {
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  gran::test_support::TempDir dir;
  const std::string path = (dir / "repacked.h5").string();
  // As gran creates files (create_file): freed space is never reused and the end of
  // allocation never pulled back, so an address seen twice is a rewrite in place.
  const hid_t fcpl = H5Pcreate(H5P_FILE_CREATE);
  H5Pset_file_space_strategy(fcpl, H5F_FSPACE_STRATEGY_NONE, false, 1);
  const hid_t fapl = H5Pcreate(H5P_FILE_ACCESS);
  gran::formats::detail::use_ordered_write_driver(fapl);
  const hid_t file = H5Fcreate(path.c_str(), H5F_ACC_TRUNC, fcpl, fapl);
  H5Pclose(fapl);
  H5Pclose(fcpl);
  RowAppender series(compressed_series(file));
  // Equal times compress to the same size row after row: without relocation most rewrites
  // would land in place.
  std::vector<haddr_t> addresses;
  for (hsize_t row = 0; row < chunk_rows; ++row) {
    const double time = 0.5;
    series.stage(&time, 1);
    H5Fflush(file, H5F_SCOPE_LOCAL);
    series.commit();
    addresses.push_back(first_chunk_address(series.get()));
  }
  std::vector<double> back(chunk_rows);
  ASSERT_GE(H5Dread(series.get(), H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, back.data()),
            0);
  EXPECT_EQ(back, std::vector<double>(chunk_rows, 0.5));
  for (std::size_t k = 1; k < addresses.size(); ++k) {
    EXPECT_NE(addresses[k], addresses[k - 1]) << "row " << k << " rewrote its chunk in place";
  }
  series.reset();
  H5Fclose(file);
}

}  // namespace
