// The fraction of contacts at their Coulomb limit (triaxial/measurements.h),
// on one Hertz–Mindlin contact slid tangentially by a known distance: the
// stored shear force is k_t s (Mindlin's no-slip k_t = 8 G* a, a = sqrt(R* U))
// until it reaches mu F_n (F_n = (4/3) E* sqrt(R*) U^(3/2)), and sits there
// after; so half the slip distance mobilises half the limit, twice it all.

#include "../dem/support.h"

#include "dem/simulation.h"
#include "triaxial/measurements.h"

#include <catch2/catch.hpp>

#include <cmath>

using namespace cemdem;
using namespace cemdem::test;

namespace {

// Two spheres of radius r overlapping by u; the upper one slides along x by
// `slide` times the distance at which the contact slips [-]. Returns the
// fraction at `level` of the limit.
double slid_fraction(double slide, double level) {
  ThreadCount one(1);
  const double r = 0.1, u = 1e-4 * r, mu = 0.31;
  const Material mat = table1(mu);
  const double rs = 0.5 * r;
  const double fn = 4.0 / 3.0 * e_star(mat, mat) * std::sqrt(rs) * std::pow(u, 1.5);
  const double kt = 8.0 * g_star(mat, mat) * std::sqrt(rs * u);
  const double distance = slide * mu * fn / kt;
  Simulation sim;
  const auto grain = sim.materials.add(mat);
  sim.particles.add(0, {0, 0, 0}, r, mat.density, grain, {});
  sim.particles.add(1, {0, 0, 2 * r - u}, r, mat.density, grain, {});
  sim.particles.fixed.assign(2, 1);
  const int steps = 200;
  const double dt = 1e-7;
  sim.set_time_step(dt);
  sim.initialise();
  sim.particles.v[1] = {distance / (steps * dt), 0, 0};
  for (int k = 0; k < steps; ++k)
    sim.step();
  sim.particles.v[1] = {};
  sim.step(); // the forces of the final position
  return mobilised_contact_fraction(sim, level);
}

} // namespace

TEST_CASE("Mobilised contacts: a contact counts once its shear force reaches the level",
          "[swave][measurements]") {
  CHECK(slid_fraction(0.5, 0.99) == 0.0);
  CHECK(slid_fraction(0.5, 0.45) == 1.0);
  CHECK(slid_fraction(0.5, 0.55) == 0.0);
  CHECK(slid_fraction(2.0, 0.99) == 1.0);
}
