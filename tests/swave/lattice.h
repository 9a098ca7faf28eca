#pragma once
// A simple-cubic lattice (or a single column, a 1-D chain) of equal Hertz
// spheres under isotropic pressure P in a periodic box, for the wave tests.
//
// Each sphere of a simple-cubic lattice of spacing a touches six neighbours;
// the face of the unit cell normal to z, of area a², carries the force of one
// contact, so σ = F/a². The spacing is a = 2R - U with U the overlap at which
// the Hertz force equals P a² (solved here by bisection); the box is periodic
// with the lattice period, so the lattice is in static equilibrium without any
// boundary and without servo.

#include "../dem/support.h"

#include "dem/hertz_mindlin.h"
#include "dem/simulation.h"

#include <array>
#include <cmath>

namespace cemdem::test {

struct CubicLattice {
  double radius = 0.1025; // R [m] (D50 = 0.205 m)
  double pressure = 1e5;  // P [Pa]
  std::array<int, 3> n{3, 3, 32};
  bool chain = false; // one column along z, periodic in z only; σ then is F/(2R)²

  double overlap = 0; // U [m]
  double spacing = 0; // a [m]
};

// The overlap U at which the Hertz force of two spheres of radius R equals
// P a² with a = 2R - U (a = 2R for the chain, whose "cell" is nominal).
inline double lattice_overlap(const PairMaterial& m, double r, double p, bool chain) {
  double lo = 0, hi = 0.5 * r;
  for (int it = 0; it < 200; ++it) {
    const double u = 0.5 * (lo + hi);
    const double a = chain ? 2 * r : 2 * r - u;
    (hertz::normal_force(m, 0.5 * r, u) > p * a * a ? hi : lo) = u;
  }
  return 0.5 * (lo + hi);
}

// Fills `sim` (empty, one material, index 0) with the lattice.
inline void build_lattice(Simulation& sim, CubicLattice& L) {
  const PairMaterial& pm = sim.materials.pair(0, 0);
  L.overlap = lattice_overlap(pm, L.radius, L.pressure, L.chain);
  L.spacing = 2 * L.radius - L.overlap;
  const double a = L.spacing, rho = sim.materials[0].density;
  GlobalId id = 1;
  for (int k = 0; k < L.n[2]; ++k)
    for (int j = 0; j < L.n[1]; ++j)
      for (int i = 0; i < L.n[0]; ++i)
        sim.particles.add(id++, {(i + 0.5) * a, (j + 0.5) * a, (k + 0.5) * a}, L.radius, rho, 0);
  sim.domain.lo = {0, 0, 0};
  sim.domain.hi = {L.n[0] * a, L.n[1] * a, L.n[2] * a};
  sim.domain.periodic =
      L.chain ? std::array<bool, 3>{false, false, true} : std::array<bool, 3>{true, true, true};
  sim.neighbor_search().set_skin(0.1 * L.radius);
}

} // namespace cemdem::test
