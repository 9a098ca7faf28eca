#pragma once
// A bonded packing shaken by random velocities: the state that
// test_checkpoint saves and resumes and test_id_order reorders. The packing
// `pk` with one material (friction 0.31, damping ratios 0.1), bonds of one
// radius (0.045 m, Table 1's stiffnesses per bond, strengths 1.5 MPa) on a
// fraction of the pairs within 0.2 mm, velocities up to 0.25 m/s and spins
// up to 1 rad/s per component. Without a packing: the set-up only (material
// and law), for a saved state to be loaded into.

#include "dem/bond_installation.h"
#include "dem/bonded_law.h"
#include "dem/packing.h"

#include <cstdint>
#include <memory>
#include <numbers>
#include <random>

namespace cemdem::test {

struct ShakenPacking {
  double fraction = 0.8;          // of the candidate pairs bonded [-]
  std::uint64_t bond_seed = 5;    // the bonds' selection
  std::uint64_t motion_seed = 99; // the velocities and spins
  int sort_interval = 1;          // neighbor-grid sort every so many rebuilds
};

inline std::unique_ptr<Simulation> shaken_bonded_packing(const Packing* pk,
                                                         const ShakenPacking& o = {}) {
  auto sim = std::make_unique<Simulation>();
  Material m;
  m.friction = 0.31;
  m.damping_normal = m.damping_shear = 0.1;
  const auto mat = sim->materials.add(m);
  sim->set_pair_interaction(std::make_unique<BondedHertzMindlinLaw>());
  if (!pk)
    return sim;
  add_to_particles(*pk, sim->particles, mat);
  sim->domain = pk->domain;
  sim->neighbor_search().set_skin(4e-4);
  sim->neighbor_search().set_sort_interval(o.sort_interval);
  BondInstallationOptions b;
  b.radius_mode = BondInstallationOptions::Radius::absolute;
  b.radius = 0.045;
  b.kn = 5e8 / (std::numbers::pi * b.radius * b.radius);
  b.ks = 1e9 / (std::numbers::pi * b.radius * b.radius);
  b.sigma_c = b.tau_c = 1.5e6;
  b.gap_tolerance = 2e-4;
  b.fraction = o.fraction;
  b.seed = o.bond_seed;
  install_bonds(*sim, b);
  std::mt19937_64 rng(o.motion_seed);
  auto u = [&] { return static_cast<double>(rng() >> 11) * 0x1.0p-53 - 0.5; };
  for (std::size_t k = 0; k < sim->particles.size(); ++k) {
    sim->particles.v[k] = Vec3{u(), u(), u()} * 0.5;
    sim->particles.w[k] = Vec3{u(), u(), u()} * 2.0;
  }
  sim->set_time_step(0.2 * sim->stable_time_step());
  sim->initialise();
  return sim;
}

} // namespace cemdem::test
