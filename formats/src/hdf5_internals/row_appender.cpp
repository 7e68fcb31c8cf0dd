#include "row_appender.hpp"

#include <zlib.h>

#include <algorithm>
#include <bit>
#include <cstring>
#include <string>

#include "hdf5_io.hpp"

namespace gran::formats::detail {

static_assert(std::endian::native == std::endian::little,
              "RowAppender writes chunks in the file's little-endian layout byte for byte");

namespace {
// Chunks are inserted into the chunk index by H5Dwrite_chunk itself, with these transfer
// properties. A version-1 B-tree node that fills up splits; with the rightmost split ratio 1.0
// the old node keeps 2K - 1 of its children, the fewest HDF5 moves: it always moves the last
// child (the index entry of the last completed frame, or above the leaves the subtree holding
// it) into the new node beside the new chunk. Until the new node is on disk, a kill can lose
// what moved (data-schema/on-disk.md).
hid_t append_transfer() {
  static const hid_t dxpl = [] {
    const hid_t p = H5Pcreate(H5P_DATASET_XFER);
    H5Pset_btree_ratios(p, 0.1, 0.5, 1.0);
    return p;
  }();
  return dxpl;
}
}  // namespace

RowAppender::RowAppender(Handle dataset) : dataset_(std::move(dataset)) {
  const hid_t d = dataset_.get();
  dims_ = shape_of(d);
  if (dims_.empty()) fail(d, "expected an extendible dataset, found a scalar");
  Handle dcpl = plist_handle(H5Dget_create_plist(d));
  if (H5Pget_layout(dcpl.get()) != H5D_CHUNKED) {
    fail(d, "expected a chunked dataset, found another storage layout");
  }
  chunk_.assign(dims_.size(), 0);
  H5Pget_chunk(dcpl.get(), static_cast<int>(chunk_.size()), chunk_.data());
  for (std::size_t k = 2; k < dims_.size(); ++k) {
    if (chunk_[k] != dims_[k]) fail(d, "expected chunks spanning every axis after the second");
  }
  Handle type = type_handle(H5Dget_type(d));
  if (H5Tget_order(type.get()) != H5T_ORDER_LE) {
    fail(d, "expected a little-endian " + describe_datatype(type.get()) + ", found another order");
  }
  element_size_ = H5Tget_size(type.get());
  row_elements_ = 1;
  for (std::size_t k = 1; k < dims_.size(); ++k)
    row_elements_ *= static_cast<std::size_t>(dims_[k]);
  const int filters = H5Pget_nfilters(dcpl.get());
  for (int k = 0; k < filters; ++k) {
    unsigned flags = 0;
    std::size_t count = 1;
    unsigned values[1] = {0};
    unsigned config = 0;
    const H5Z_filter_t filter = H5Pget_filter2(dcpl.get(), static_cast<unsigned>(k), &flags, &count,
                                               values, 0, nullptr, &config);
    if (filter == H5Z_FILTER_SHUFFLE && k == 0) {
      shuffle_ = true;
    } else if (filter == H5Z_FILTER_DEFLATE && k == filters - 1) {
      deflate_level_ = count > 0 ? static_cast<int>(values[0]) : 6;
    } else {
      fail(d, "expected no filters or shuffle + deflate, found filter " + std::to_string(filter));
    }
  }
  // H5Dwrite_chunk needs the chunk index to exist, and HDF5 creates it with the first chunk:
  // write one row and cut it off again.
  if (dims_[0] == 0) {
    std::vector<hsize_t> one = dims_;
    one[0] = 1;
    H5Dset_extent(d, one.data());
    std::vector<unsigned char> zeros(row_elements_ * element_size_, 0);
    Handle memtype = type_handle(H5Tcopy(type.get()));
    if (H5Dwrite(d, memtype.get(), H5S_ALL, H5S_ALL, H5P_DEFAULT, zeros.data()) < 0 ||
        H5Dset_extent(d, dims_.data()) < 0) {
      fail(d, "expected to create the chunk index, found that HDF5 refused");
    }
  }
}

void RowAppender::load_block(hsize_t block) {
  if (block == block_index_) return;
  const hsize_t rows_per_block = chunk_[0];
  const std::size_t row_bytes = row_elements_ * element_size_;
  block_.assign(static_cast<std::size_t>(rows_per_block) * row_bytes, 0);
  // Rows of this block already inside the extent (a file reopened in the middle of a block).
  const hsize_t first = block * rows_per_block;
  if (first < dims_[0]) {
    Handle type = type_handle(H5Dget_type(dataset_.get()));
    read_rows(dataset_.get(), type.get(), first, std::min(dims_[0], first + rows_per_block) - first,
              block_.data());
  }
  block_index_ = block;
}

void RowAppender::write_block(hsize_t block) {
  const hid_t d = dataset_.get();
  const std::size_t rows_per_block = static_cast<std::size_t>(chunk_[0]);
  const std::size_t tail =
      row_elements_ / (dims_.size() > 1 ? static_cast<std::size_t>(dims_[1]) : 1);
  const std::size_t per_row = dims_.size() > 1 ? static_cast<std::size_t>(dims_[1]) : 1;
  const std::size_t per_chunk = dims_.size() > 1 ? static_cast<std::size_t>(chunk_[1]) : 1;
  const std::size_t slab_bytes = tail * element_size_;  // one particle's (or one value's) bytes
  const std::size_t chunk_elements = rows_per_block * per_chunk * tail;
  chunk_buffer_.resize(chunk_elements * element_size_);
  std::vector<hsize_t> offset(dims_.size(), 0);
  offset[0] = block * chunk_[0];
  for (std::size_t first = 0; first < per_row; first += per_chunk) {
    const std::size_t taken = std::min(per_chunk, per_row - first);
    if (taken < per_chunk) std::fill(chunk_buffer_.begin(), chunk_buffer_.end(), 0);
    for (std::size_t r = 0; r < rows_per_block; ++r) {
      std::memcpy(chunk_buffer_.data() + r * per_chunk * slab_bytes,
                  block_.data() + (r * per_row + first) * slab_bytes, taken * slab_bytes);
    }
    const unsigned char* bytes = chunk_buffer_.data();
    std::size_t size = chunk_buffer_.size();
    if (shuffle_ && element_size_ > 1) {
      // HDF5's shuffle filter: byte b of element i goes to b * elements + i.
      shuffled_.resize(size);
      for (std::size_t i = 0; i < chunk_elements; ++i) {
        for (std::size_t b = 0; b < element_size_; ++b) {
          shuffled_[b * chunk_elements + i] = bytes[i * element_size_ + b];
        }
      }
      bytes = shuffled_.data();
    }
    if (deflate_level_ >= 0) {
      uLongf compressed_size = compressBound(static_cast<uLong>(size));
      compressed_.resize(compressed_size);
      if (compress2(compressed_.data(), &compressed_size, bytes, static_cast<uLong>(size),
                    deflate_level_) != Z_OK) {
        fail(d, "expected to compress a chunk, found a zlib error");
      }
      bytes = compressed_.data();
      size = compressed_size;
    }
    if (offset.size() > 1) offset[1] = first;
    if (deflate_level_ >= 0 && rows_per_block > 1) {
      // HDF5 rewrites a chunk in place when its new size equals the stored one. A SIGKILL can
      // cut that write at a page boundary, and a compressed chunk half old, half new fails to
      // inflate, losing its committed rows. One zero byte after the deflate stream (which
      // inflate stops before) makes the size differ, so the chunk moves to new space instead.
      // gran's own multi-row series are uncompressed, where a torn rewrite leaves the
      // committed rows byte-identical; this serves files compressed afterwards (h5repack).
      hsize_t stored = 0;
      if (H5Dget_chunk_storage_size(d, offset.data(), &stored) >= 0 && stored == size) {
        if (compressed_.size() <= size) compressed_.resize(size + 1);
        compressed_[size] = 0;
        bytes = compressed_.data();
        ++size;
      }
    }
    if (H5Dwrite_chunk(d, append_transfer(), 0, offset.data(), size, bytes) < 0) {
      fail(d, "expected to write rows, found that HDF5 refused (disk full or file closed?)");
    }
  }
}

void RowAppender::stage(const void* data, hsize_t count) {
  const auto* bytes = static_cast<const unsigned char*>(data);
  const std::size_t row_bytes = row_elements_ * element_size_;
  const hsize_t begin = dims_[0] + staged_;
  const hsize_t end = begin + count;
  for (hsize_t row = begin; row < end;) {
    const hsize_t block = row / chunk_[0];
    if (block * chunk_[0] > dims_[0]) {
      // H5Dwrite_chunk only writes a chunk that starts inside the extent or right at its end:
      // put the rows staged so far on disk, then let the extent reach this chunk.
      if (H5Fflush(dataset_.get(), H5F_SCOPE_LOCAL) < 0) {
        fail(dataset_.get(), "expected to flush staged rows to disk, found an error");
      }
      const hsize_t reached = block * chunk_[0];
      staged_ -= reached - dims_[0];
      std::vector<hsize_t> dims = dims_;
      dims[0] = reached;
      if (H5Dset_extent(dataset_.get(), dims.data()) < 0) {
        fail(dataset_.get(), "expected an extendible dataset, found that its extent cannot change");
      }
      dims_ = dims;
    }
    load_block(block);
    const hsize_t last = std::min(end, (block + 1) * chunk_[0]);
    std::memcpy(block_.data() + static_cast<std::size_t>(row - block * chunk_[0]) * row_bytes,
                bytes + static_cast<std::size_t>(row - begin) * row_bytes,
                static_cast<std::size_t>(last - row) * row_bytes);
    write_block(block);
    row = last;
  }
  staged_ += count;
}

void RowAppender::commit() {
  if (staged_ == 0) return;
  std::vector<hsize_t> dims = dims_;
  dims[0] += staged_;
  if (H5Dset_extent(dataset_.get(), dims.data()) < 0) {
    fail(dataset_.get(), "expected an extendible dataset, found that its extent cannot change");
  }
  dims_ = dims;
  staged_ = 0;
}

void RowAppender::set_rows(hsize_t rows) {
  detail::set_rows(dataset_.get(), rows);
  dims_[0] = rows;
  staged_ = 0;
  block_index_ = ~hsize_t{0};
}

}  // namespace gran::formats::detail
