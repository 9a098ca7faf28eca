#pragma once
// Two spheres of the Table 1 material joined by one parallel bond, both held
// (fixed: their velocities and spins are prescribed by the test, never
// integrated). The numbers the tests compare with are computed here from the
// bond's radius and the Table 1 stiffness, not through the code under test.

#include "dem/bond_installation.h"
#include "dem/bonded_law.h"
#include "dem/simulation.h"

#include <cmath>
#include <memory>
#include <numbers>

namespace cemdem::test {

struct BondPairSpec {
  double radius_a = 0.1, radius_b = 0.1; // [m]
  double gap = 1e-5;                     // surface gap at installation [m]; < 0: overlap
  double bond_radius = 0.05;             // R̄ [m]
  double kn_bond = 5e8;                  // Table 1 normal stiffness [N/m]
  double ks_bond = 1e9;                  // Table 1 shear stiffness [N/m]
  double sigma_c = 5e6, tau_c = 5e6;     // Table 1 strengths [Pa]
  double moment_factor = 1;              // β̄ [-]
  double dt = 1e-6;                      // [s]
  bool b_first = false; // store b at local index 0, so the pair runs j -> i in bond terms
  Vec3 axis{0, 0, 1};   // direction a -> b
};

struct BondPair {
  Simulation sim;
  BondedHertzMindlinLaw* law = nullptr;
  std::size_t a = 0, b = 1; // local indices (set after installation)
  BondPairSpec spec;

  // Area and stiffness per area from the spec, independently of the code.
  double area() const { return std::numbers::pi * spec.bond_radius * spec.bond_radius; }
  double inertia() const { return std::numbers::pi * std::pow(spec.bond_radius, 4) / 4; }
  double polar() const { return std::numbers::pi * std::pow(spec.bond_radius, 4) / 2; }
  double kn() const { return spec.kn_bond / area(); }
  double ks() const { return spec.ks_bond / area(); }

  explicit BondPair(const BondPairSpec& s) : spec(s) {
    Material m;
    m.name = "table1";
    m.shear_modulus = 2.9e9;
    m.poisson_ratio = 0.31;
    m.density = 2650;
    m.friction = 0.31;
    const auto mat = sim.materials.add(m);
    auto l = std::make_unique<BondedHertzMindlinLaw>();
    law = l.get();
    sim.set_pair_interaction(std::move(l));
    const Vec3 n = s.axis / norm(s.axis);
    const Vec3 xa{0.3, 0.4, 0.5};
    const Vec3 xb = xa + (s.radius_a + s.radius_b + s.gap) * n;
    if (s.b_first) {
      sim.particles.add(2, xb, s.radius_b, m.density, mat);
      sim.particles.add(1, xa, s.radius_a, m.density, mat);
    } else {
      sim.particles.add(1, xa, s.radius_a, m.density, mat);
      sim.particles.add(2, xb, s.radius_b, m.density, mat);
    }
    sim.particles.fixed[0] = sim.particles.fixed[1] = 1;
    sim.neighbor_search().set_skin(0.01);
    sim.neighbor_search().set_sort_interval(0);
    BondInstallationOptions o;
    o.radius_mode = BondInstallationOptions::Radius::absolute;
    o.radius = s.bond_radius;
    o.kn = kn();
    o.ks = ks();
    o.sigma_c = s.sigma_c;
    o.tau_c = s.tau_c;
    o.moment_factor = s.moment_factor;
    o.gap_tolerance = std::max(2 * s.gap, 1e-6);
    install_bonds(sim, o);
    a = sim.particles.find(1);
    b = sim.particles.find(2);
    sim.set_time_step(s.dt);
    sim.initialise();
  }

  const Bond& bond() const { return law->bonds().at(0); }
  Particles& p() { return sim.particles; }

  // Force of the pair on particle `k` in the last force evaluation.
  Vec3 force_on(std::size_t k) const {
    const PairList& pl = sim.pairs();
    const auto out = sim.pair_output();
    Vec3 f;
    for (std::size_t q = 0; q < pl.size(); ++q) {
      if (pl.j[q] == k)
        f += out[q].force;
      if (pl.i[q] == k)
        f -= out[q].force;
    }
    return f;
  }
  Vec3 torque_on(std::size_t k) const {
    const PairList& pl = sim.pairs();
    const auto out = sim.pair_output();
    Vec3 t;
    for (std::size_t q = 0; q < pl.size(); ++q) {
      if (pl.j[q] == k)
        t += out[q].torque_j;
      if (pl.i[q] == k)
        t += out[q].torque_i;
    }
    return t;
  }
};

} // namespace cemdem::test
