#pragma once
// Private to gran::formats: the HDF5 file driver gran writes trajectories with.

#include <hdf5.h>

#include <string>

namespace gran::formats::detail {

/// Sets the ordered-write driver on a file-access property list. It is HDF5's POSIX (sec2)
/// driver with one difference: every write since the last flush is held in memory and put on
/// disk at the next flush in an order that keeps the file readable if the process is killed
/// between any two writes (data-schema/on-disk.md, "Write order"):
///   1. blocks past the end of the file as it stood after the last flush (new chunks, new index
///      nodes), in address order;
///   2. the superblock, whose end-of-allocation address now covers them;
///   3. chunk-index (version-1 B-tree) nodes rewritten in place, the root's level first, so a
///      node that hands entries to a new sibling is rewritten only after its parent points at
///      that sibling;
///   4. every other block rewritten in place (object headers), in address order; the object
///      headers within one page in one write (a kill leaves them all old or all new).
/// Freed space is never handed back (the driver's free is a no-op), so no new block can land on
/// space that the file on disk still refers to. Index nodes and object headers are allocated
/// so that none crosses a page boundary, where a SIGKILL can cut a write. Files it writes are
/// read by any driver.
void use_ordered_write_driver(hid_t file_access);

/// The errno of the first write (or close) the system refused in the file last opened with the
/// driver under `name` (e.g. ENOSPC: the disk is full), or 0. From that write on, the driver
/// puts nothing more on disk: the file stays as the writes before it left it, which is a
/// consistent file holding every frame completed before (the write order above). Its flushes
/// and its close then report success, so that HDF5 can release the file (HDF5 keeps a file
/// whose close failed and closes it again at exit, where it crashes); the writer asks here
/// after every flush and after closing.
int ordered_write_failure(const std::string& name);

/// Makes the next object header allocated in the file opened with the driver under `name` start
/// at a page boundary, so that the headers created right after it share one page, which the
/// driver rewrites with one write (step's and position's extents: data-schema/on-disk.md).
void ordered_write_start_page(const std::string& name);

}  // namespace gran::formats::detail
