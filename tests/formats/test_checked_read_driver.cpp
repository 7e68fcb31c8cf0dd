// The HDF5 file driver gran's readers open files with (formats/src/checked_read_driver.cpp):
// reads like the default driver, refuses reads whose address range wraps past 2^64 (which
// HDF5's own end-of-file check lets through, and its metadata accumulator then crashes on), and
// offers no metadata accumulator, and refuses global heap collections whose objects HDF5 would
// loop over for ever or read past.

#include <gtest/gtest.h>
#include <hdf5.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cstdint>
#include <fstream>
#include <iterator>
#include <limits>
#include <string>
#include <variant>
#include <vector>

#include "../common/temp_dir.hpp"
#include "gran/formats/error.hpp"
#include "hdf5_io.hpp"
#include "parameters_io.hpp"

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

/// The bytes of the file at `path`.
std::vector<char> file_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

/// The offset of the first global heap collection ("GCOL", version 1) in `bytes`, or their size.
std::size_t first_collection(const std::vector<char>& bytes) {
  const std::string signature("GCOL\x01\x00\x00\x00", 8);
  return static_cast<std::size_t>(
      std::search(bytes.begin(), bytes.end(), signature.begin(), signature.end()) - bytes.begin());
}

/// Replaces the file at `path` by `bytes`.
void rewrite(const std::string& path, const std::vector<char>& bytes) {
  std::ofstream(path, std::ios::binary | std::ios::trunc)
      .write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
}

/// A file holding the scalar variable-length string /text, whose characters HDF5 keeps as
/// object 1 of a global heap collection; the free space after it is object 0.
std::string string_file(const gran::test_support::TempDir& dir, const std::string& text) {
  const std::string path = (dir / "string.h5").string();
  const hid_t file = H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
  const hid_t type = H5Tcopy(H5T_C_S1);
  H5Tset_size(type, H5T_VARIABLE);
  const hid_t space = H5Screate(H5S_SCALAR);
  const hid_t dataset =
      H5Dcreate2(file, "text", type, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  const char* value = text.c_str();
  H5Dwrite(dataset, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, &value);
  H5Dclose(dataset);
  H5Sclose(space);
  H5Tclose(type);
  H5Fclose(file);
  return path;
}

/// Reads /text through the checked driver; false if HDF5 refuses. A hang (the defect this
/// guards against) ends the test process by SIGALRM instead of stalling the suite.
bool read_text(const std::string& path, std::string& text) {
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  const hid_t fapl = checked_access();
  const hid_t file = H5Fopen(path.c_str(), H5F_ACC_RDONLY, fapl);
  H5Pclose(fapl);
  if (file < 0) return false;
  const hid_t dataset = H5Dopen2(file, "text", H5P_DEFAULT);
  const hid_t type = H5Dget_type(dataset);
  char* value = nullptr;
  alarm(60);
  const bool read = H5Dread(dataset, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, &value) >= 0;
  alarm(0);
  if (read && value != nullptr) text = value;
  if (read) H5free_memory(value);
  H5Tclose(type);
  H5Dclose(dataset);
  H5Fclose(file);
  return read;
}

/// Overwrites the 8-byte size field of the object that follows object 1 in the file's only
/// global heap collection (16-byte collection header, 16-byte object headers, 8-byte padding).
void damage_free_space_size(const std::string& path, std::size_t text_size, std::uint64_t size) {
  std::vector<char> bytes = file_bytes(path);
  const std::size_t collection = first_collection(bytes);
  ASSERT_LT(collection, bytes.size()) << "no global heap collection in " << path;
  const std::size_t free_space =
      collection + 16 + 16 + (text_size + 1 + 7) / 8 * 8;  // the string and its NUL
  ASSERT_EQ(bytes[free_space], 0) << "object 0 expected after object 1";
  for (std::size_t k = 0; k < 8; ++k)
    bytes[free_space + 8 + k] = static_cast<char>((size >> (8 * k)) & 0xff);
  rewrite(path, bytes);
}

TEST(CheckedReadDriver, ReadsVariableLengthStrings) {
  gran::test_support::TempDir dir;
  std::string text;
  ASSERT_TRUE(read_text(string_file(dir, "gran-sim --seed 5"), text));
  EXPECT_EQ(text, "gran-sim --seed 5");
}

TEST(CheckedReadDriver, RefusesAGlobalHeapCollectionWhoseWalkCannotAdvance) {
  // A free-space object of size 0 makes HDF5 1.10 step by 0 bytes for ever (a zeroed block in
  // a hostile file did this).
  gran::test_support::TempDir dir;
  const std::string command = "gran-sim --seed 5";
  const std::string path = string_file(dir, command);
  damage_free_space_size(path, command.size(), 0);
  std::string text;
  EXPECT_FALSE(read_text(path, text));
}

TEST(CheckedReadDriver, RefusesAGlobalHeapObjectThatOverrunsItsCollection) {
  gran::test_support::TempDir dir;
  const std::string command = "gran-sim --seed 5";
  const std::string path = string_file(dir, command);
  damage_free_space_size(path, command.size(), std::uint64_t{1} << 40);
  std::string text;
  EXPECT_FALSE(read_text(path, text));
}

/// A file holding /parameters/command_line, a scalar variable-length string dataset, and the
/// same string as attribute "unit" of /parameters; both values point into the one global heap
/// collection.
std::string heap_strings_file(const gran::test_support::TempDir& dir, const std::string& text) {
  const std::string path = (dir / "heap.h5").string();
  const hid_t file = H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
  const hid_t group = H5Gcreate2(file, "parameters", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  const hid_t type = H5Tcopy(H5T_C_S1);
  H5Tset_size(type, H5T_VARIABLE);
  const hid_t space = H5Screate(H5S_SCALAR);
  const char* value = text.c_str();
  const hid_t dataset =
      H5Dcreate2(group, "command_line", type, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  H5Dwrite(dataset, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, &value);
  const hid_t attr = H5Acreate2(group, "unit", type, space, H5P_DEFAULT, H5P_DEFAULT);
  H5Awrite(attr, type, &value);
  H5Aclose(attr);
  H5Dclose(dataset);
  H5Sclose(space);
  H5Tclose(type);
  H5Gclose(group);
  H5Fclose(file);
  return path;
}

/// Sets the object index of every stored string ID (length, collection address, index) that
/// points at the file's collection to `index`; returns how many it changed.
int set_heap_indices(const std::string& path, std::size_t length, std::uint32_t index) {
  std::vector<char> bytes = file_bytes(path);
  const std::uint64_t collection = first_collection(bytes);
  if (collection == bytes.size()) return 0;
  std::string id(12, '\0');  // length (4), collection address (8)
  for (std::size_t k = 0; k < 4; ++k) id[k] = static_cast<char>((length >> (8 * k)) & 0xff);
  for (std::size_t k = 0; k < 8; ++k) id[4 + k] = static_cast<char>((collection >> (8 * k)) & 0xff);
  int changed = 0;
  for (auto it = std::search(bytes.begin(), bytes.end(), id.begin(), id.end()); it != bytes.end();
       it = std::search(it + 1, bytes.end(), id.begin(), id.end())) {
    for (std::size_t k = 0; k < 4; ++k)
      it[static_cast<std::ptrdiff_t>(12 + k)] = static_cast<char>((index >> (8 * k)) & 0xff);
    ++changed;
  }
  rewrite(path, bytes);
  return changed;
}

TEST(HeapReferences, ReadsIntactStringsOfDatasetsAndAttributes) {
  gran::test_support::TempDir dir;
  const std::string path = heap_strings_file(dir, "gran-sim --seed 5");
  const gran::formats::detail::Handle file = gran::formats::detail::open_file(path, false);
  const gran::formats::detail::Handle group =
      gran::formats::detail::open_group(file.get(), "parameters");
  const auto parameters = gran::formats::detail::read_parameters(group.get());
  EXPECT_EQ(std::get<std::string>(parameters.at("command_line")), "gran-sim --seed 5");
  EXPECT_EQ(std::get<std::string>(parameters.at("unit")), "gran-sim --seed 5");
  EXPECT_EQ(gran::formats::detail::read_string_attribute(group.get(), "unit"), "gran-sim --seed 5");
}

TEST(HeapReferences, RefusesAStringWhoseHeapObjectDoesNotExist) {
  // HDF5 1.10 indexes its table of the collection's objects with the stored index unchecked:
  // an index past the table is a segmentation fault in H5HG_read (h5py's too). Without the
  // check this test dies of SIGSEGV.
  gran::test_support::TempDir dir;
  const std::string text = "gran-sim --seed 5";
  const std::string path = heap_strings_file(dir, text);
  ASSERT_EQ(set_heap_indices(path, text.size(), 70000), 2);
  const gran::formats::detail::Handle file = gran::formats::detail::open_file(path, false);
  const gran::formats::detail::Handle group =
      gran::formats::detail::open_group(file.get(), "parameters");
  try {
    gran::formats::detail::read_parameters(group.get());
    FAIL() << "a damaged heap index was followed";
  } catch (const gran::formats::FormatError& error) {
    EXPECT_NE(std::string(error.what()).find("/parameters"), std::string::npos) << error.what();
    // HDF5 1.10 needs gran's check, which names the object; 1.14 refuses the read itself.
    const char* expected =
        H5_VERSION_GE(1, 14, 0) ? "found one HDF5 cannot read (damaged)" : "heap object 70000";
    EXPECT_NE(std::string(error.what()).find(expected), std::string::npos) << error.what();
  }
  EXPECT_THROW(gran::formats::detail::read_string_attribute(group.get(), "unit"),
               gran::formats::FormatError);
}

TEST(HeapReferences, RefusesAStringLongerThanItsStoredLength) {
  // The stored length sizes HDF5's buffer; the heap object's size is what it copies into it.
  gran::test_support::TempDir dir;
  const std::string path = heap_strings_file(dir, "gran-sim --seed 5");
  std::vector<char> bytes = file_bytes(path);
  // Each ID's length field: 17 (the text) becomes 3.
  const std::uint64_t collection = first_collection(bytes);
  std::string id(12, '\0');
  id[0] = 17;
  for (std::size_t k = 0; k < 8; ++k) id[4 + k] = static_cast<char>((collection >> (8 * k)) & 0xff);
  int changed = 0;
  for (auto it = std::search(bytes.begin(), bytes.end(), id.begin(), id.end()); it != bytes.end();
       it = std::search(it + 1, bytes.end(), id.begin(), id.end())) {
    *it = 3;
    ++changed;
  }
  ASSERT_EQ(changed, 2);
  rewrite(path, bytes);
  const gran::formats::detail::Handle file = gran::formats::detail::open_file(path, false);
  const gran::formats::detail::Handle group =
      gran::formats::detail::open_group(file.get(), "parameters");
  EXPECT_THROW(gran::formats::detail::read_parameters(group.get()), gran::formats::FormatError);
  EXPECT_THROW(gran::formats::detail::read_string_attribute(group.get(), "unit"),
               gran::formats::FormatError);
}

/// A file holding /src (10 doubles) and /view, a virtual dataset mapping all of it, whose
/// mapping block (a global heap object) HDF5 decodes when it opens the view.
std::string virtual_file(const gran::test_support::TempDir& dir) {
  const std::string path = (dir / "view.h5").string();
  const hid_t file = H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
  const hsize_t n = 10;
  const hid_t space = H5Screate_simple(1, &n, nullptr);
  const hid_t source =
      H5Dcreate2(file, "src", H5T_IEEE_F64LE, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  const std::vector<double> values(n, 1.5);
  H5Dwrite(source, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, values.data());
  const hid_t dcpl = H5Pcreate(H5P_DATASET_CREATE);
  // The view's side as a hyperslab (as h5py writes it): a selection with a rank to damage.
  const hid_t mapped = H5Scopy(space);
  const hsize_t start = 0;
  H5Sselect_hyperslab(mapped, H5S_SELECT_SET, &start, nullptr, &n, nullptr);
  H5Pset_virtual(dcpl, mapped, ".", "/src", space);
  H5Sclose(mapped);
  const hid_t view =
      H5Dcreate2(file, "view", H5T_IEEE_F64LE, space, H5P_DEFAULT, dcpl, H5P_DEFAULT);
  H5Dclose(view);
  H5Pclose(dcpl);
  H5Dclose(source);
  H5Sclose(space);
  H5Fclose(file);
  return path;
}

TEST(HeapReferences, RefusesAVirtualDatasetWhoseMappingsAreDamaged) {
  // A damaged selection rank in the mapping block: HDF5 1.10 decodes it into arrays of 32
  // before it checks the block's checksum, and glibc aborts the process on the overrun (h5py's
  // too). Without the check this test dies of SIGABRT.
  gran::test_support::TempDir dir;
  const std::string path = virtual_file(dir);
  {
    const gran::formats::detail::Handle file = gran::formats::detail::open_file(path, false);
    EXPECT_NO_THROW(gran::formats::detail::open_dataset(file.get(), "view"));
  }
  std::vector<char> bytes = file_bytes(path);
  // The serialized hyperslab: type 2, version 1, reserved, length 16, then its rank.
  const std::string hyperslab("\x02\0\0\0\x01\0\0\0\0\0\0\0\x10\0\0\0", 16);
  const auto at = std::search(bytes.begin(), bytes.end(), hyperslab.begin(), hyperslab.end());
  ASSERT_NE(at, bytes.end()) << "no serialized hyperslab selection in " << path;
  at[16] = static_cast<char>(200);
  rewrite(path, bytes);
  const gran::formats::detail::Handle file = gran::formats::detail::open_file(path, false);
  try {
    gran::formats::detail::open_dataset(file.get(), "view");
    FAIL() << "a damaged mapping block was decoded";
  } catch (const gran::formats::FormatError& error) {
    EXPECT_NE(std::string(error.what()).find("/view"), std::string::npos) << error.what();
  }
}

TEST(HeapReferences, RefusesAGroupWithADamagedLinkMessage) {
  // A group tracking link creation order keeps its links as messages in its (version-1,
  // unchecksummed) header. HDF5 1.10 lists them by building a table first; when a message fails
  // to decode it frees entries it never set: a crash in free() whenever that memory held
  // something (a corpus file did), so the check must refuse the group before HDF5 lists it.
  gran::test_support::TempDir dir;
  const std::string path = (dir / "links.h5").string();
  {
    const hid_t file = H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
    const hid_t gcpl = H5Pcreate(H5P_GROUP_CREATE);
    H5Pset_link_creation_order(gcpl, H5P_CRT_ORDER_TRACKED | H5P_CRT_ORDER_INDEXED);
    const hid_t group = H5Gcreate2(file, "bath", H5P_DEFAULT, gcpl, H5P_DEFAULT);
    for (const char* name : {"alpha", "kick", "temperature"}) {
      H5Gclose(H5Gcreate2(group, name, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT));
    }
    H5Gclose(group);
    H5Pclose(gcpl);
    H5Fclose(file);
  }
  {
    const gran::formats::detail::Handle file = gran::formats::detail::open_file(path, false);
    const gran::formats::detail::Handle group =
        gran::formats::detail::open_group(file.get(), "bath");
    EXPECT_EQ(gran::formats::detail::children(group.get()),
              (std::vector<std::string>{"alpha", "kick", "temperature"}));
  }
  std::vector<char> bytes = file_bytes(path);
  // The link message of "kick": version 1, flags 0x04 (creation order), the order (8 bytes),
  // the name's length (1 byte), the name. Its version becomes 7.
  const std::string name("\x04kick", 5);
  const auto at = std::search(bytes.begin(), bytes.end(), name.begin(), name.end());
  ASSERT_NE(at, bytes.end());
  ASSERT_EQ(at[-10], 1) << "expected the link message's version 10 bytes before its name";
  at[-10] = 7;
  rewrite(path, bytes);
  const gran::formats::detail::Handle file = gran::formats::detail::open_file(path, false);
  const gran::formats::detail::Handle group = gran::formats::detail::open_group(file.get(), "bath");
  try {
    gran::formats::detail::children(group.get());
    FAIL() << "a damaged link message was listed";
  } catch (const gran::formats::FormatError& error) {
    // HDF5 1.10 needs gran's check of the messages; 1.14 refuses the listing itself.
    const char* expected = H5_VERSION_GE(1, 14, 0)
                               ? "/bath: expected a group whose links can be listed, found an "
                                 "unreadable group"
                               : "/bath: expected a group whose links HDF5 can read, found a "
                                 "damaged link message";
    EXPECT_NE(std::string(error.what()).find(expected), std::string::npos) << error.what();
  }
}

}  // namespace
