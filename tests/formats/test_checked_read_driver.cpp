// The HDF5 file driver gran's readers open files with (formats/src/checked_read_driver.cpp):
// reads like the default driver, refuses reads whose address range wraps past 2^64 (which
// HDF5's own end-of-file check lets through, and its metadata accumulator then crashes on), and
// offers no metadata accumulator.

#include <gtest/gtest.h>
#include <hdf5.h>

#include <array>
#include <cstdint>
#include <limits>
#include <string>

#include "../common/temp_dir.hpp"
#include "hdf5_io.hpp"

namespace {

using gran::formats::detail::checked_read_driver;

hid_t checked_access() {
  const hid_t fapl = H5Pcreate(H5P_FILE_ACCESS);
  H5Pset_driver(fapl, checked_read_driver(), nullptr);
  return fapl;
}

/// A file holding the dataset /values = {1, 2, 3, 4}, written with the default driver.
std::string small_file(const gran::test_support::TempDir& dir) {
  const std::string path = (dir / "small.h5").string();
  const hid_t file = H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
  const hsize_t n = 4;
  const hid_t space = H5Screate_simple(1, &n, nullptr);
  const hid_t dataset =
      H5Dcreate2(file, "values", H5T_IEEE_F64LE, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  const std::array<double, 4> values{1.0, 2.0, 3.0, 4.0};
  H5Dwrite(dataset, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, values.data());
  H5Dclose(dataset);
  H5Sclose(space);
  H5Fclose(file);
  return path;
}

TEST(CheckedReadDriver, ReadsWhatTheDefaultDriverWrote) {
  gran::test_support::TempDir dir;
  const std::string path = small_file(dir);
  const hid_t fapl = checked_access();
  const hid_t file = H5Fopen(path.c_str(), H5F_ACC_RDONLY, fapl);
  ASSERT_GE(file, 0);
  const hid_t dataset = H5Dopen2(file, "values", H5P_DEFAULT);
  std::array<double, 4> values{};
  ASSERT_GE(H5Dread(dataset, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, values.data()), 0);
  EXPECT_EQ(values, (std::array<double, 4>{1.0, 2.0, 3.0, 4.0}));
  H5Dclose(dataset);
  H5Fclose(file);
  H5Pclose(fapl);
}

TEST(CheckedReadDriver, RefusesWritingAndReadsThatWrapPastTheLastAddress) {
  gran::test_support::TempDir dir;
  const std::string path = small_file(dir);
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  const hid_t fapl = checked_access();
  EXPECT_LT(H5Fopen(path.c_str(), H5F_ACC_RDWR, fapl), 0);

  H5FD_t* raw = H5FDopen(path.c_str(), H5F_ACC_RDONLY, fapl, HADDR_UNDEF);
  ASSERT_NE(raw, nullptr);
  unsigned long features = 0;
  ASSERT_GE(H5FDquery(raw, &features), 0);
  EXPECT_EQ(features & H5FD_FEAT_ACCUMULATE_METADATA, 0UL);
  ASSERT_GE(H5FDset_eoa(raw, H5FD_MEM_SUPER, 1 << 20), 0);
  std::array<unsigned char, 8> signature{};
  ASSERT_GE(H5FDread(raw, H5FD_MEM_SUPER, H5P_DEFAULT, 0, 8, signature.data()), 0);
  EXPECT_EQ(signature[1], 'H');  // "\x89HDF\r\n\x1a\n"
  // An undefined address (every bit set) with a low bit flipped: address + size wraps to a
  // small number, below the end of allocation.
  const haddr_t damaged = std::numeric_limits<haddr_t>::max() - 4;
  EXPECT_LT(H5FDread(raw, H5FD_MEM_OHDR, H5P_DEFAULT, damaged, 8, signature.data()), 0);
  EXPECT_LT(H5FDread(raw, H5FD_MEM_OHDR, H5P_DEFAULT, std::uint64_t{1} << 63, 8, signature.data()),
            0);
  H5FDclose(raw);
  H5Pclose(fapl);
}

}  // namespace
