#pragma once
// Spheres stored as a structure of arrays.
//
// Each attribute is its own contiguous array so that the integrator streams
// through exactly the data it needs. A particle's local index changes when the
// container is sorted for locality (and, later, when particles migrate between
// MPI ranks); its global id never does, and all history (contacts, bonds,
// tracking) is keyed by the global id.

#include "dem/vec3.h"

#include <cstdint>
#include <span>
#include <vector>

namespace cemdem {

using GlobalId = std::uint64_t;

class Particles {
public:
  std::vector<GlobalId> id;
  std::vector<Vec3> x;         // centre position [m]
  std::vector<Vec3> v;         // translational velocity [m/s]
  std::vector<Vec3> w;         // angular velocity [rad/s]
  std::vector<Vec3> f;         // force accumulated this step [N]
  std::vector<Vec3> t;         // torque accumulated this step [N m]
  std::vector<double> radius;  // [m]
  std::vector<double> mass;    // inertial mass, including any density scaling [kg]
  std::vector<double> inertia; // moment of inertia about the centre [kg m^2]
  std::vector<std::uint16_t> material;
  std::vector<std::uint8_t> fixed; // 1: velocity prescribed, not integrated
  // 1: a ghost, a copy of a particle another MPI rank owns (distributed/),
  // which the pairs see but boundaries and energy sums do not. Empty: no
  // ghosts (every serial run).
  std::vector<std::uint8_t> ghost;

  std::size_t size() const { return id.size(); }
  bool empty() const { return id.empty(); }
  bool is_ghost(std::size_t k) const { return !ghost.empty() && ghost[k] != 0; }

  // Appends a sphere of the given density; mass and inertia follow from it.
  std::size_t add(GlobalId gid, const Vec3& pos, double r, double density, std::uint16_t mat,
                  const Vec3& vel = {}, const Vec3& omega = {});

  // Applies the permutation new_index -> old_index to every attribute; a
  // shorter `new_to_old` keeps the particles it names only.
  void reorder(std::span<const std::size_t> new_to_old);

  void zero_forces();

  // Index of the particle with this global id, or size() when absent. O(N):
  // for set-up and tracking, never inside the step.
  std::size_t find(GlobalId gid) const;

  GlobalId next_free_id() const;
};

} // namespace cemdem
