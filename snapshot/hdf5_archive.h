#pragma once
// The HDF5 back end of the state archive (dem/state_archive.h): the checkpoint
// file DIR/checkpoint.h5, readable by h5py.
//
// Layout: every entry "a/b/name" is the dataset /a/b/name (groups created on
// the way) with a "units" attribute (SI; "1" for pure numbers, "" for indices,
// ids and flags). Arrays are 1-D, Vec3 arrays (N,3) float64; scalars are
// 0-d datasets (h5py: f["simulation/time"][()]), a Vec3 scalar a (3,) array;
// strings are variable-length UTF-8 scalars. Integer and float widths are
// exactly those of the archive kinds (little-endian), so a round trip is bit
// for bit. The root carries attrs format = "cemdem-checkpoint", version = 1.
//
// Atomic: create() writes PATH.part; commit() flushes, closes and renames it
// over PATH, so an interrupted write leaves the previous checkpoint intact.
// An archive destroyed without commit() removes its .part.
//
// The HDF5 calls are the openmpi flavour of snapshot/hdf5_detail.h; this
// header includes neither HDF5 nor MPI.

#include "dem/state_archive.h"

#include <filesystem>
#include <memory>

namespace cemdem {

class Hdf5Archive : public StateArchive {
public:
  // A new archive to be written to `path` (via PATH.part). Throws Error.
  static std::unique_ptr<Hdf5Archive> create(const std::filesystem::path& path);
  // An existing archive, read-only. Throws Error on a missing file, a file
  // that is not HDF5, or one that is not a cemdem checkpoint.
  static std::unique_ptr<Hdf5Archive> open(const std::filesystem::path& path);

  ~Hdf5Archive() override;
  Hdf5Archive(const Hdf5Archive&) = delete;
  Hdf5Archive& operator=(const Hdf5Archive&) = delete;

  // Closes the file and renames PATH.part to PATH (create() only).
  void commit();
  std::string description() const override;
  const std::filesystem::path& path() const;

protected:
  void write(const std::string& name, ArchiveKind kind, const void* data, std::size_t n,
             bool scalar, std::string_view units) override;
  std::size_t count(const std::string& name, ArchiveKind kind, bool scalar) const override;
  void read(const std::string& name, ArchiveKind kind, void* data, std::size_t n) const override;
  void read_range(const std::string& name, ArchiveKind kind, std::size_t first, std::size_t n,
                  void* data) const override;
  void write_string(const std::string& name, const std::string& s) override;
  std::string read_string(const std::string& name) const override;
  bool has(const std::string& name) const override;
  std::optional<Shape> shape(const std::string& name) const override;

private:
  struct Impl;
  explicit Hdf5Archive(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

} // namespace cemdem
