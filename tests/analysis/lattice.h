#pragma once
// Regular sphere packings built in the test, with their contacts found by
// distance, as snapshot data: what the closed-form checks run on.

#include "snapshot/snapshots.h"

#include <cmath>
#include <vector>

namespace cemdem::test {

// Touching spheres of radius r on an FCC lattice (cube edge a = 2 sqrt(2) r),
// cells [-n, n)^3 about the origin.
inline SnapshotParticles fcc(double r, int n) {
  const double a = 2.0 * std::sqrt(2.0) * r;
  const Vec3 basis[4] = {{0, 0, 0}, {0.5, 0.5, 0}, {0.5, 0, 0.5}, {0, 0.5, 0.5}};
  SnapshotParticles p;
  GlobalId id = 0;
  for (int i = -n; i < n; ++i)
    for (int j = -n; j < n; ++j)
      for (int k = -n; k < n; ++k)
        for (const Vec3& b : basis) {
          p.id.push_back(id++);
          p.position.push_back(a * Vec3{i + b.x, j + b.y, k + b.z});
          p.radius.push_back(r);
        }
  const std::size_t m = p.id.size();
  p.velocity.assign(m, {});
  p.angular_velocity.assign(m, {});
  p.material.assign(m, 0);
  return p;
}

// Pairs whose centre distance is within 1e-9 of the sum of the radii, with
// unit normals from i to j and unit normal force.
inline SnapshotContacts touching(const SnapshotParticles& p) {
  SnapshotContacts c;
  for (std::size_t a = 0; a < p.size(); ++a)
    for (std::size_t b = a + 1; b < p.size(); ++b) {
      const Vec3 d = p.position[b] - p.position[a];
      const double reach = p.radius[a] + p.radius[b];
      if (std::abs(d.x) > reach * 1.01 || std::abs(d.y) > reach * 1.01 ||
          std::abs(d.z) > reach * 1.01)
        continue;
      const double l = norm(d);
      if (std::abs(l - reach) > 1e-9 * reach)
        continue;
      c.i.push_back(p.id[a]);
      c.j.push_back(p.id[b]);
      c.normal.push_back(d / l);
      c.normal_force.push_back(1.0);
      c.shear_force.push_back({});
    }
  return c;
}

} // namespace cemdem::test

namespace cemdem::test {

// An FCC block with its contacts and the contact count of each grain.
struct SnapshotLattice {
  SnapshotParticles particles;
  SnapshotContacts contacts;
  std::vector<int> counts;
};

inline SnapshotLattice fcc_with_contacts(double r, int n) {
  SnapshotLattice l;
  l.particles = fcc(r, n);
  l.contacts = touching(l.particles);
  l.counts.assign(l.particles.size(), 0);
  // Ids are rows.
  for (std::size_t q = 0; q < l.contacts.size(); ++q) {
    ++l.counts[l.contacts.i[q]];
    ++l.counts[l.contacts.j[q]];
  }
  return l;
}

} // namespace cemdem::test
