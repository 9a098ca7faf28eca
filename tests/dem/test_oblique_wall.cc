// Issue 2, test 3: oblique impact of a sphere on a rigid plane in gross
// sliding, against rigid-body impulse mechanics with Coulomb friction.
//
// While the contact point slides throughout the impact, the tangential
// impulse is mu times the normal impulse J_n = m (1 + e) v_n (v_n > 0 the
// approach speed, e measured from the normal velocities of the same impact).
// With t the unit sliding direction of the contact point and n the wall's
// normal (into the particle):
//   Delta v . t = -mu (1 + e) v_n,
//   R Delta omega . (t x n) = -(5/2) mu (1 + e) v_n   (I = (2/5) m R^2),
// i.e. the spin about n x t (the rolling axis of motion along t) grows by
// (5/2) mu (1 + e) v_n / R. Gross sliding throughout needs
// v_t > (7/2) mu (1 + e) v_n (Maw, Barber & Fawcett 1976; Wu, Thornton & Li 2003).
// These are rigid-body results: the code applies the contact force at the
// middle of the overlap, a lever arm R - U/2, so R Delta omega falls short of
// them by about U_max/(2R) weighted over the impulse (0.1 % to 0.5 % here).

#include "support.h"

#include "dem/plane_wall.h"
#include "dem/simulation.h"

#include <catch2/catch.hpp>

#include <cmath>
#include <memory>

using namespace cemdem;
using namespace cemdem::test;

namespace {

struct Oblique {
  double restitution = 0, dvt = 0, r_dw = 0, slip_after = 0, vn_out_of_plane = 0;
};

Oblique oblique_impact(const Vec3& wall_normal, const Vec3& tangent, double vn, double vt,
                       double mu, double beta_n, double beta_s) {
  ThreadCount one_thread(1);
  const Vec3 n = wall_normal / norm(wall_normal);
  const Vec3 t = tangent / norm(tangent);
  REQUIRE(std::abs(dot(n, t)) < 1e-15);
  const double r = 0.1;
  const Material mat = table1(mu, beta_n, beta_s);
  const double m = sphere_mass(r, mat.density);
  const double es = e_star(mat, mat);
  const double tc = 2.868 * std::pow(m * m / (r * es * es * vn), 0.2);
  const double dt = tc / 2000;

  Simulation sim;
  const auto grain = sim.materials.add(mat);
  const auto wall = sim.materials.add(mat);
  const Vec3 point{0.3, -0.2, 0.1};
  sim.add_boundary(std::make_unique<PlaneWall>("floor", point, n, wall));
  const double gap0 = 10.5 * vn * dt;
  const Vec3 x0 = point + (r + gap0) * n + Vec3{0.01, 0.02, 0.03} - dot({0.01, 0.02, 0.03}, n) * n;
  const Vec3 v0 = vt * t - vn * n;
  sim.particles.add(0, x0, r, mat.density, grain, v0);
  sim.neighbor_search().set_skin(0.01 * r);
  sim.set_time_step(dt);
  sim.initialise();

  auto overlap = [&] { return r - dot(sim.particles.x[0] - point, n); };
  bool touched = false;
  for (int k = 0; k < 10000; ++k) {
    sim.step();
    if (overlap() > 0)
      touched = true;
    else if (touched)
      break;
  }
  REQUIRE(touched);
  sim.step(); // in free flight
  const Vec3 v = sim.particles.v[0], w = sim.particles.w[0];
  Oblique o;
  o.restitution = dot(v, n) / vn;
  o.dvt = dot(v - v0, t);
  o.r_dw = r * dot(w, cross(t, n));
  // Slip speed of the contact point along t at the end (> 0: still sliding).
  o.slip_after = dot(v + cross(w, -r * n), t);
  o.vn_out_of_plane = std::abs(dot(v, cross(n, t))) + std::abs(dot(w, n)) * r;
  return o;
}

} // namespace

TEST_CASE("Oblique impact on a wall in gross sliding: tangential and spin impulses",
          "[dem][wall][friction]") {
  struct Case {
    const char* name;
    Vec3 n, t;
    double vn, vt, mu, beta_n, beta_s;
  };
  const double s = std::sqrt(0.5);
  const Case cases[] = {
      {"floor, along x", {0, 0, 1}, {1, 0, 0}, 1.0, 5.0, 0.3, 0.2, 0.2},
      {"floor, undamped", {0, 0, 1}, {1, 0, 0}, 1.0, 5.0, 0.3, 0.0, 0.0},
      {"tilted wall, oblique direction", {0, s, s}, {s, 0.5, -0.5}, 0.5, 4.0, 0.3, 0.1, 0.3},
      {"floor, fast", {0, 0, 1}, {0, -1, 0}, 3.0, 20.0, 0.5, 0.05, 0.1},
  };
  for (const Case& c : cases) {
    const Oblique o = oblique_impact(c.n, c.t, c.vn, c.vt, c.mu, c.beta_n, c.beta_s);
    const double jn = c.mu * (1 + o.restitution) * c.vn;
    INFO(c.name << ": e = " << o.restitution << ", dv_t = " << o.dvt << " (expected " << -jn
                << "), R dw = " << o.r_dw << " (expected " << -2.5 * jn
                << "), final slip speed = " << o.slip_after);
    REQUIRE(c.vt > 3.5 * jn); // gross sliding throughout, by the analysis
    CHECK(o.slip_after > 0);
    CHECK(rel_err(o.dvt, -jn) < 0.01);
    CHECK(rel_err(o.r_dw, -2.5 * jn) < 0.01);
    CHECK(o.vn_out_of_plane < 1e-12 * c.vt);
    if (c.beta_n == 0)
      CHECK(std::abs(o.restitution - 1) < 1e-3);
  }
}
