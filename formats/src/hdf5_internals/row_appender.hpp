#pragma once
// Private to gran::formats: appending rows to an extendible chunked dataset so that a writer
// killed at any moment leaves every reader (gran, h5py, h5dump, MDAnalysis) a dataset whose
// rows are all complete. data-schema/on-disk.md has the order and why it is safe.
//
// Relies on HDF5 internals; verified on HDF5 1.10.8 and 1.14.5 (data-schema/on-disk.md).

#include <hdf5.h>

#include <cstddef>
#include <vector>

#include "hdf5_handles.hpp"

namespace gran::formats::detail {

/// stage() writes the chunks holding new rows past the dataset's extent with H5Dwrite_chunk
/// (compressing them itself when the dataset is shuffle + deflate), so their data and chunk-index
/// entries reach the file while no reader can see them yet; commit() then grows the extent over
/// the staged rows. A file flush between the two makes the extent grow only over rows on disk.
class RowAppender {
 public:
  RowAppender() = default;
  /// Takes over an open extendible dataset (one unlimited first dimension).
  explicit RowAppender(Handle dataset);

  [[nodiscard]] hid_t get() const { return dataset_.get(); }
  explicit operator bool() const { return dataset_.valid(); }
  /// Rows inside the extent (staged rows excluded).
  [[nodiscard]] hsize_t rows() const { return dims_.empty() ? 0 : dims_[0]; }

  /// Writes `count` rows past the extent (or past rows already staged). `data` holds whole rows
  /// in the dataset's file type, which must be little-endian like the host.
  void stage(const void* data, hsize_t count);
  /// Grows the extent over every staged row.
  void commit();
  /// Sets the extent to `rows` (shrinks or grows) and drops staged rows.
  void set_rows(hsize_t rows);
  void reset() { dataset_.reset(); }

 private:
  void load_block(hsize_t block);
  void write_block(hsize_t block);

  Handle dataset_;
  std::vector<hsize_t> dims_;   ///< committed extent
  std::vector<hsize_t> chunk_;  ///< chunk dimensions
  hsize_t staged_ = 0;
  std::size_t element_size_ = 0;
  std::size_t row_elements_ = 0;  ///< elements in one row (trailing dimensions)
  bool shuffle_ = false;
  int deflate_level_ = -1;            ///< -1: no deflate
  std::vector<unsigned char> block_;  ///< the chunk rows of block `block_index_`, whole rows
  hsize_t block_index_ = ~hsize_t{0};
  std::vector<unsigned char> chunk_buffer_, shuffled_, compressed_;
};

}  // namespace gran::formats::detail
