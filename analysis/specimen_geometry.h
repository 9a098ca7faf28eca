#pragma once
// Where the specimen is in a snapshot: the box of its grains (radii included),
// read as a cylinder about z, and its median grain size. The central xz-plane
// of the paper's maps is y = centre.y.

#include "dem/vec3.h"
#include "snapshot/snapshots.h"

#include <vector>

namespace cemdem::analysis {

struct SpecimenGeometry {
  Vec3 centre;                 // middle of the box [m]
  double radius = 0;           // half the box's width in x and y (the larger) [m]
  double z_min = 0, z_max = 0; // [m]
  double d50 = 0;              // median diameter by mass [m]
  double height() const { return z_max - z_min; }
};

// Throws Error when the snapshot has no particles.
SpecimenGeometry specimen_geometry(const SnapshotParticles& p);

// Row of each contact's particles in p (contacts name global ids).
struct ContactRows {
  std::vector<std::size_t> i, j;
};
ContactRows contact_rows(const SnapshotParticles& p, const SnapshotContacts& c);

} // namespace cemdem::analysis
