#pragma once
// A POSIX file driver for HDF5 that never lets HDF5 see a write fail.
//
// HDF5 1.10 does not survive a failed write: after ENOSPC or EFBIG in a flush
// its metadata cache is inconsistent, and closing the file (or the library, at
// exit) crashes. Through this driver every write that fails is recorded
// (errno, sticky) and kept in memory instead, so HDF5 goes on seeing the file
// it wrote and closes it cleanly; the caller asks check_io() after its HDF5
// calls and throws WriteError.
//
// It also keeps the file's last committed state intact until the next
// commit: writes below the length the file had at the last commit (HDF5's
// in-place updates of its superblock, groups and object headers) are held in
// memory and written by commit_io(); writes beyond it go straight to the
// file. A process killed between commits, or a write that fails, leaves
// the file of the last commit with at most an unreferenced tail, and closing
// after a failure cuts that tail off. A file closed without a failure is
// committed by the close.
//
// Private to coupling/ (hdf5_archive.cc, snapshots.cc).

#include "snapshot/hdf5_detail.h"

#include <filesystem>

namespace cemdem::hdf5_detail {

// A new file access property list selecting the driver; the caller closes it.
hid_t checked_fapl();
// errno of the last open(2) of the driver that failed in this thread (0: none).
int last_open_error();
// errno of the first failed write, truncation or close of `file`, opened
// through checked_fapl() (0: none).
int io_error(hid_t file);
// Throws WriteError naming `name` when a write of `file` failed.
void check_io(hid_t file, const std::filesystem::path& name);
// Writes what is held since the last commit, and with `durable` fsyncs the
// file; the file as it is becomes the state a failure falls back to. Throws
// WriteError naming `name`.
void commit_io(hid_t file, const std::filesystem::path& name, bool durable);
// Closes `file`; throws WriteError naming `name` when its last writes
// failed, Error when HDF5 refuses.
void close_checked(Handle& file, const std::filesystem::path& name);
// H5Fcreate through the driver in the 1.10 format (superblock 3: the
// superblock, object headers and chunk indexes carry checksums that libhdf5
// verifies before parsing, so damaged metadata is refused instead of read
// into a crash, tests/fuzz/hdf5_crashes; the 1.8 format still indexed chunks
// with an unchecked B-tree); throws WriteError (the file cannot be made) or
// Error naming `name`. Files opened for appending keep their format.
Handle create_checked(const std::filesystem::path& name);
// Creation properties for every group cemdem writes: its attributes stay in
// the object header however many there are. The 1.8 format and later move more
// than 8 into dense storage (a fractal heap), whose H5Ocopy of
// variable-length strings segfaults in libhdf5 1.10.8 (a snapshot file
// continued after a restart).
Handle compact_attributes();
// H5Fopen (read and write) through the driver; throws Error naming `name`.
Handle open_checked(const std::filesystem::path& name);

} // namespace cemdem::hdf5_detail
