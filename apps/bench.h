#pragma once
// `cemdem bench`: times the step loop on a dense packing at rest.
//
// The packing is a LAMMPS/LIGGGHTS data file (--packing, `.xz` allowed) or one
// built here of N spheres (dem/packing.h). Material, time step and skin are
// those of ../shared/bench/peers/README.md, so that `liggghts` does the same
// work on the same file: G = 2.9e9 Pa, nu = 0.31, mu = 0.31, restitution 0.5
// (damping ratio from dem/restitution.h), dt = 5.976061e-5 s, skin 0.0205 m.
// 100 warm-up steps are not timed; then M steps are.
//
// With --bonds every touching pair carries a parallel bond: the cemented
// kernel of the paper's 5 % specimens (Table 1 stiffness 5e8 / 1e9 Pa/m per
// area, bond radius 0.0475 m, the one the 5 % cement content gives at D50 =
// 0.205 m), at the peers' step or the bonds' stable step if that is shorter.
// No peer runs this; it tracks the cemented cases' speed.

#include <cstddef>
#include <string>

namespace cemdem {

struct BenchOptions {
  std::string packing;           // LAMMPS data file; empty: build one
  std::size_t particles = 50000; // size of a built packing
  std::size_t steps = 1000;      // timed steps
  int threads = 0;               // OpenMP threads; 0: the OpenMP default
  bool bonds = false;            // bond every touching pair (cemented kernel)
};

// Prints the result on stdout; returns the exit code (0). Bad input throws
// cemdem::Error (one line, naming the file and line).
int run_bench(const BenchOptions& options);

} // namespace cemdem
