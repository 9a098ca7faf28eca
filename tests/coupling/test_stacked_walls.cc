// The paper's stacked-wall membrane (coupling/stacked_walls.h): a grain pressed
// into a ring feels the Hertz force of its overlap, the rings' reaction is
// what the grains feel, and with thousands of grains, so that the search and
// the contact law run on all threads, one and two threads give the same
// forces, torques, ring stresses and ring motion to the last bit.

#include "coupling/stacked_walls.h"
#include "dem/hertz_mindlin.h"
#include "shell_support.h"

#include <catch2/catch.hpp>
#include <omp.h>

#include <cmath>
#include <numbers>

using namespace cemdem;
using namespace cemdem::test;

namespace {

struct Outcome {
  std::vector<Vec3> f, t;
  std::vector<double> radius, stress;
  Vec3 wall_force;
  EnergyTally dissipated;
  std::size_t contacts = 0;
};

// Grains on 30 layers of 120 just inside 6 rings of radius 1 m, each pressed
// into its ring by up to 15 % of its radius, sliding and spinning; three steps
// with the servo driving the rings towards 50 kPa.
Outcome run(int threads) {
  const int previous_threads = omp_get_max_threads();
  omp_set_num_threads(threads);
  const GrainAndWall m = grain_and_wall();
  const MaterialTable& materials = m.table;
  StackedWalls walls(6, 1.0, 0.0, 1.0, m.wall, ServoGain{});
  walls.set_confining_stress(50e3);
  Particles p = grains_pressed_into_cylinder(30, 120, m.grain, 7);
  Outcome out;
  const double dt = 1e-6;
  for (int step = 0; step < 3; ++step) {
    std::fill(p.f.begin(), p.f.end(), Vec3{});
    std::fill(p.t.begin(), p.t.end(), Vec3{});
    walls.add_forces(p, materials, dt, out.dissipated);
    walls.advance(step * dt, dt);
    for (std::size_t k = 0; k < p.size(); ++k)
      p.x[k] += dt * p.v[k];
  }
  out.f = p.f;
  out.t = p.t;
  for (std::size_t k = 0; k < walls.rings(); ++k) {
    out.radius.push_back(walls.ring_radius(k));
    out.stress.push_back(walls.ring_stress(k));
  }
  out.wall_force = walls.force();
  out.contacts = walls.contacts();
  omp_set_num_threads(previous_threads);
  return out;
}

bool same(const Vec3& a, const Vec3& b) {
  return a.x == b.x && a.y == b.y && a.z == b.z;
}

} // namespace

TEST_CASE("a grain pressed into a ring feels the Hertz force of its overlap", "[stacked]") {
  const GrainAndWall m = grain_and_wall();
  const MaterialTable& materials = m.table;
  StackedWalls walls(4, 0.5, 0.0, 1.0, m.wall, ServoGain{});
  Particles p;
  const double r = 0.02, overlap = 1e-4, angle = 0.7;
  const double rho = 0.5 - r + overlap;
  p.add(0, {rho * std::cos(angle), rho * std::sin(angle), 0.6}, r, 2650, m.grain);
  EnergyTally dissipated;
  walls.add_forces(p, materials, 1e-6, dissipated);
  // Wall flat and rigid on the grain's scale: R* = r, the pair's E*.
  const double fn = hertz::normal_force(materials.pair(m.wall, m.grain), r, overlap);
  CHECK(p.f[0].x == Approx(-fn * std::cos(angle)).epsilon(1e-12));
  CHECK(p.f[0].y == Approx(-fn * std::sin(angle)).epsilon(1e-12));
  CHECK(std::abs(p.f[0].z) < 1e-12 * fn);
  // Ring 2 of 4 holds z = 0.6; it alone carries the reaction.
  CHECK(walls.ring_stress(2) == Approx(fn / (2 * std::numbers::pi * 0.5 * 0.25)).epsilon(1e-12));
  CHECK(walls.ring_stress(1) == 0.0);
  CHECK(walls.contacts() == 1);
}

TEST_CASE("stacked walls give the same contacts on one and two threads, and the rings' reaction "
          "is what the grains feel",
          "[stacked]") {
  const Outcome a = run(1), b = run(2);
  REQUIRE(a.contacts > 1000); // the parallel sweep and law are exercised
  REQUIRE(a.contacts == b.contacts);
  for (std::size_t k = 0; k < a.f.size(); ++k) {
    CHECK(same(a.f[k], b.f[k]));
    CHECK(same(a.t[k], b.t[k]));
  }
  CHECK(a.radius == b.radius);
  CHECK(a.stress == b.stress);
  CHECK(same(a.wall_force, b.wall_force));
  CHECK(a.dissipated.damping == b.dissipated.damping);
  CHECK(a.dissipated.friction == b.dissipated.friction);
  // The rings push the grains only; what they report is minus the grains' sum.
  Vec3 sum;
  double scale = 0;
  for (const Vec3& f : a.f) {
    sum += f;
    scale += norm(f);
  }
  CHECK(norm(sum + a.wall_force) < 1e-12 * scale);
}
