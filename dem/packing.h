#pragma once
// Dense random packings of spheres in a periodic cube, for the benchmark and
// for element tests.
//
// Diameters follow a grain-size distribution that is linear by mass between
// d_min and d_max (the paper's D50 = 0.205 m, Cu = D60/D10 = 1.2 for the
// defaults). By number the density is proportional to the mass density over
// d^3, so d is sampled by inverting the number CDF
// F(d) = (d_min^-2 - d^-2) / (d_min^-2 - d_max^-2).
//
// Protocol, all in the DEM step loop (Simulation) with the real Hertz–Mindlin
// stiffness, no friction, dashpots (beta = 0.5), a velocity drag and a cap on
// the displacement per step: uniformly random centres with the spheres
// enlarged to solid fraction 0.66, quenched while they shrink to the target
// solid fraction; relaxation; then the sizes follow the mean overlap to its
// target (the pressure), relaxing after each adjustment; velocities are zero
// on return. A packing takes ~1,450 steps. Everything is drawn from
// one std::mt19937_64 with hand-written uniform deviates, so a seed gives the
// same packing on every platform and for any number of threads.

#include "dem/domain.h"
#include "dem/material.h"
#include "dem/particles.h"

#include <cstdint>
#include <vector>

namespace cemdem {

struct PackingOptions {
  std::size_t particles = 50000;
  double d_min = 0.1697;        // [m]
  double d_max = 0.2403;        // [m]
  double solid_fraction = 0.63; // target of the quench [-]
  // Mean overlap of the touching pairs over the mean diameter at rest [-]: sets
  // the confining pressure (~ E* (overlap/d)^1.5). The sizes are adjusted to it
  // after the quench, so the final solid fraction is near, not at, the target.
  // 2.4e-4 is that of the peers' standard packing.
  double mean_overlap = 2.4e-4;
  double density = 2650;        // [kg/m^3]
  double shear_modulus = 2.9e9; // G during compression [Pa]
  double poisson_ratio = 0.31;
  std::uint64_t seed = 20241;
  bool verbose = false; // progress lines on stdout
};

struct Packing {
  Domain domain;              // periodic cube [0, L]^3
  std::vector<Vec3> x;        // centres [m]
  std::vector<double> radius; // [m]
  double density = 0;         // [kg/m^3]
  double solid_fraction = 0;  // achieved [-]
  double contacts_per_particle = 0;
  double mean_overlap = 0; // mean overlap of touching pairs / mean diameter [-]
  std::size_t steps = 0;   // DEM steps spent
};

// Diameter of the GSD at number-CDF value u in [0, 1).
double packing_diameter(const PackingOptions& o, double u);

Packing build_packing(const PackingOptions& o);

// Appends the spheres (global ids 1..N) of material `material`.
void add_to_particles(const Packing& pk, Particles& p, std::uint16_t material);

} // namespace cemdem
