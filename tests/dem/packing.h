#pragma once
// Quick packings for the many-particle tests: a jittered simple-cubic lattice
// of polydisperse spheres with random velocities and spins.

#include "support.h"

#include "dem/simulation.h"

#include <cstddef>

namespace cemdem::test {

struct LatticeSpec {
  int nx = 10, ny = 10, nz = 10;
  double spacing = 0.025;      // lattice constant [m]
  Vec3 origin{0, 0, 0};        // corner of the lattice cell block [m]
  double r0 = 0.01;            // mean radius [m]
  double polydispersity = 0.2; // radii uniform in r0 (1 +- this)
  double jitter = 0.0;         // position jitter, +- this [m]
  double speed = 0.0;          // velocity components uniform in +- this [m/s]
  double spin = 0.0;           // spin components uniform in +- this [rad/s]
};

// Adds the lattice to `sim` with material `mat`; ids are 1000 + a shuffled
// order so that they are not the local indices. Returns the number added.
inline std::size_t add_lattice(Simulation& sim, std::uint16_t mat, const LatticeSpec& s, Rng& rng) {
  const double rho = sim.materials[mat].density;
  std::size_t count = 0;
  const std::size_t n = static_cast<std::size_t>(s.nx) * s.ny * s.nz;
  for (int k = 0; k < s.nz; ++k)
    for (int j = 0; j < s.ny; ++j)
      for (int i = 0; i < s.nx; ++i) {
        const Vec3 x =
            s.origin + s.spacing * Vec3{i + 0.5, j + 0.5, k + 0.5} + rng.in_cube(s.jitter);
        const double r = s.r0 * rng.uniform(1 - s.polydispersity, 1 + s.polydispersity);
        const GlobalId id = 1000 + (count * 7919) % n; // 7919 is prime: a permutation
        sim.particles.add(id, x, r, rho, mat, rng.in_cube(s.speed), rng.in_cube(s.spin));
        ++count;
      }
  return count;
}

} // namespace cemdem::test
