#pragma once
// The contacts the analysis counts, as PFC (the paper's code) counts them:
// every touching pair of snapshots.h5 (contacts/), plus every intact bonded
// pair whose grains have separated (a bond across a gap: not in contacts/,
// but it carries the bond's force, often tension). Their normal runs from
// centre to centre; their force is the bond's (bonds/force, on gid_b).

#include "snapshot/snapshots.h"

#include <vector>

namespace cemdem::analysis {

struct ContactSet {
  std::vector<std::size_t> i, j;    // rows of the snapshot's particles
  std::vector<Vec3> normal;         // unit, i to j
  std::vector<double> normal_force; // > 0 compression [N]
  std::vector<double> shear_force;  // magnitude [N]
  std::size_t touching = 0;         // the first `touching` are contacts/, the rest bonded gaps
  std::size_t size() const { return i.size(); }
  std::size_t bonded_gaps() const { return size() - touching; }
};

// Throws Error when a contact or bond names a grain that is not in `s`.
// Bonded gaps wider than the two radii (a bond across a periodic boundary,
// whose minimum image the snapshot cannot give) are left out.
ContactSet contact_set(const Snapshot& s);

// Contacts per particle (rows of the snapshot's particles).
std::vector<int> contact_counts(const ContactSet& c, std::size_t particles);

} // namespace cemdem::analysis
