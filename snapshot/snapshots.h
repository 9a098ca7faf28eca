#pragma once
// DIR/snapshots.h5: the state of a run at chosen moments (end of every stage,
// chosen axial strains), for the microscale analysis (fabric, force
// statistics, local maps, breakage maps). Plain HDF5 (C API, the openmpi
// flavour deal.II links), readable by h5py; this header includes neither HDF5
// nor MPI.
//
// Layout (SI units; every dataset has a "units" attribute):
//
//   /                      attrs: format = "cemdem-snapshots", version = 1
//   /snapshots/000000      one group per snapshot, numbered in the order written
//     attrs: index (uint64), label (str), step (uint64), time (f64 [s]), and the
//            caller's JSON attributes flattened: nested keys joined with '.',
//            numbers as int64/uint64/f64, booleans as h5py's bool enum, strings
//            as variable-length UTF-8, arrays of numbers as 1-D arrays, anything
//            else as its JSON text. The names index/label/step/time are reserved.
//     particles/           N rows, sorted by global id (so row k is the same grain
//                          in every snapshot as long as no grain is added or removed)
//       id                 (N)   uint64  global id
//       position           (N,3) f64     centre [m]
//       radius             (N)   f64     [m]
//       velocity           (N,3) f64     [m/s]
//       angular_velocity   (N,3) f64     [rad/s]
//       material           (N)   uint16  index in the run's material table
//     contacts/            M touching particle pairs (centre distance < Ra+Rb),
//                          oriented i < j by global id, sorted by (i, j)
//       i, j               (M)   uint64  global ids
//       normal             (M,3) f64     unit normal from i to j
//       overlap            (M)   f64     Ri + Rj - |xj - xi| > 0 [m]
//       point              (M,3) f64     contact point xi + (Ri - overlap/2) n [m]
//                                        (wrapped into the box along periodic axes)
//       force              (M,3) f64     force on j (i gets its negative) [N]: the
//                                        whole pair force of the last force
//                                        evaluation (Simulation::pair_output()),
//                                        i.e. contact + intact bond where bonded
//       normal_force       (M)   f64     force . normal, > 0 compression [N]
//       shear_force        (M,3) f64     force - normal_force normal [N]
//       bond               (M)   int32   row of the pair's intact bond in bonds/, -1: none
//     bonds/               only when the pair law carries bonds; B rows,
//                          every bond of the store (intact and broken), in store order
//       gid_a, gid_b       (B)   uint64  the bond's frame: n from a to b, quantities act on b
//       state              (B)   uint8   0 intact, 1 broken in tension (normal), 2 broken in shear
//       radius             (B)   f64     R̄ [m]
//       force              (B,3) f64     F̄n n + F̄s on b [N] (a broken bond: its last force)
//       moment             (B,3) f64     M̄t n + M̄b on b [N m]
//       position           (B,3) f64     bond centre xa + (Ra + gap/2) n_now, the middle
//                                        of the gap or overlap, from the current positions
//
// Not written: contacts with boundaries (platens, rings, membrane facets) —
// the boundary stresses are in history.csv and the snapshot attributes; bonded
// pairs with a gap are not contacts (their bond is in bonds/). The contact
// force of a bonded contact alone is contacts/force minus the bond's force
// (signed by the bond's orientation).
//
// Atomic: the file is written as PATH.part and kept open; each snapshot is
// flushed, so the .part of a failed run is readable up to its last snapshot.
// close() gives the file its final name; the destructor of a file that was not
// closed leaves the .part (a run that failed).

#include "dem/particles.h"
#include "dem/vec3.h"

#include <nlohmann/json.hpp>

#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

namespace cemdem {

class Simulation;

class SnapshotFile {
public:
  // Creates PATH.part (truncating one left by an earlier run). Throws Error.
  explicit SnapshotFile(std::filesystem::path path);
  // Continues the file of an interrupted run (PATH.part, or PATH when that run
  // had finished) with its first `keep` snapshots: they are copied into a new
  // PATH.part and later ones (written after a checkpoint) dropped. Throws Error.
  SnapshotFile(std::filesystem::path path, std::size_t keep);
  ~SnapshotFile();
  SnapshotFile(const SnapshotFile&) = delete;
  SnapshotFile& operator=(const SnapshotFile&) = delete;

  // Appends a snapshot of `sim` (its particles, pairs and last pair forces;
  // call after a force evaluation) and returns its index. `attributes` must be
  // a JSON object (or null). Throws Error.
  std::size_t write(const std::string& label, const Simulation& sim,
                    const nlohmann::json& attributes = nlohmann::json::object());
  // Closes the file and renames PATH.part to PATH. Idempotent.
  void close();

  std::size_t size() const;                  // snapshots written
  const std::filesystem::path& path() const; // the final name
  bool closed() const;

private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// What list_snapshots() returns for one snapshot.
struct SnapshotInfo {
  std::size_t index = 0;
  std::string name; // group name, e.g. "000003"
  std::string label;
  std::uint64_t step = 0;
  double time = 0;
  nlohmann::json attributes; // every attribute of the group, flat (index, label, ... too)
};

struct SnapshotParticles {
  std::vector<GlobalId> id;
  std::vector<Vec3> position, velocity, angular_velocity;
  std::vector<double> radius;
  std::vector<std::uint16_t> material;
  std::size_t size() const { return id.size(); }
};

struct SnapshotContacts {
  std::vector<GlobalId> i, j;
  std::vector<Vec3> normal, point, force, shear_force;
  std::vector<double> overlap, normal_force;
  std::vector<std::int32_t> bond;
  std::size_t size() const { return i.size(); }
};

struct SnapshotBonds {
  std::vector<GlobalId> gid_a, gid_b;
  std::vector<std::uint8_t> state; // BondState values
  std::vector<double> radius;
  std::vector<Vec3> force, moment, position;
  std::size_t size() const { return gid_a.size(); }
};

struct Snapshot {
  SnapshotInfo info;
  SnapshotParticles particles;
  SnapshotContacts contacts;
  bool has_bonds = false;
  SnapshotBonds bonds;
};

// The snapshots of the file at `path` (a finished snapshots.h5, or the .part
// of a failed run), in order. Throws Error on a missing or foreign file.
std::vector<SnapshotInfo> list_snapshots(const std::filesystem::path& path);
// Snapshot number `index` (as in SnapshotInfo::index). Throws Error.
Snapshot read_snapshot(const std::filesystem::path& path, std::size_t index);

} // namespace cemdem
