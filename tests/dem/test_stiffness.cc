// Issue 2, test 4: the Hertz–Mindlin stiffnesses of the code against the PFC
// form of DESIGN.md and against Mindlin's 8 G* a, for unequal spheres of one
// material; and the incremental shear spring against k_s times the tangential
// displacement.

#include "support.h"

#include "dem/hertz_mindlin.h"
#include "dem/simulation.h"

#include <catch2/catch.hpp>

#include <cmath>

using namespace cemdem;
using cemdem::test::rel_err;

namespace {

// PFC (Itasca, "Hertz contact model"): R~ = 2RaRb/(Ra+Rb),
// secant k_n = 2G sqrt(2R~)/(3(1-nu)) sqrt(U), k_s = 2(3G^2(1-nu)R~)^(1/3)/(2-nu) F_n^(1/3).
double pfc_kn(double g, double nu, double r_tilde, double u) {
  return 2 * g * std::sqrt(2 * r_tilde) / (3 * (1 - nu)) * std::sqrt(u);
}
double pfc_ks(double g, double nu, double r_tilde, double fn) {
  return 2 * std::cbrt(3 * g * g * (1 - nu) * r_tilde) / (2 - nu) * std::cbrt(fn);
}

} // namespace

TEST_CASE("PFC Hertz-Mindlin stiffnesses equal the E* G* R* form and Mindlin 8G*a",
          "[dem][hertz]") {
  const Material mat = test::table1(0.3);
  const double g = mat.shear_modulus, nu = mat.poisson_ratio;
  const PairMaterial pm = mix(mat, mat);

  // The effective moduli of one material: E* = G/(1-nu), G* = G/(2(2-nu)).
  CHECK(rel_err(pm.e_star, g / (1 - nu)) < 1e-14);
  CHECK(rel_err(pm.g_star, g / (2 * (2 - nu))) < 1e-14);
  CHECK(rel_err(pm.e_star, test::e_star(mat, mat)) < 1e-14);
  CHECK(rel_err(pm.g_star, test::g_star(mat, mat)) < 1e-14);

  const double radii[][2] = {{0.1, 0.1}, {0.1, 0.037}, {0.2051, 0.0113}, {1e-3, 7e-4}};
  for (const auto& rr : radii) {
    const double ra = rr[0], rb = rr[1];
    const double r_tilde = 2 * ra * rb / (ra + rb);
    const double r_star = ra * rb / (ra + rb);
    for (double strain : {1e-7, 1e-5, 1e-3, 2e-2}) {
      const double u = strain * std::min(ra, rb);
      INFO("Ra = " << ra << " Rb = " << rb << " U = " << u);
      const double fn = hertz::normal_force(pm, r_star, u);
      const double kn_pfc = pfc_kn(g, nu, r_tilde, u);
      CHECK(rel_err(fn / u, kn_pfc) < 1e-13);
      // Tangent stiffness dF/dU = 1.5 k_n (secant).
      CHECK(rel_err(hertz::normal_stiffness_tangent(pm, r_star, u), 1.5 * kn_pfc) < 1e-13);
      // Energy (8/15) E* sqrt(R*) U^(5/2) = integral of F dU = 0.4 F U.
      CHECK(rel_err(hertz::normal_energy(pm, r_star, u), 0.4 * kn_pfc * u * u) < 1e-13);

      const double ks = hertz::shear_stiffness(pm, r_star, u);
      // PFC k_s evaluated with the PFC normal force.
      CHECK(rel_err(ks, pfc_ks(g, nu, r_tilde, kn_pfc * u)) < 1e-13);
      // Mindlin (1949): k_s = 8 G* a with a = sqrt(R* U), G* = G/(2(2-nu)).
      const double a = std::sqrt(r_star * u);
      CHECK(rel_err(ks, 8 * (g / (2 * (2 - nu))) * a) < 1e-13);
      // Hertz: a = sqrt(R* U).
      CHECK(rel_err(hertz::contact_radius(r_star, u), a) < 1e-14);
    }
  }
}

TEST_CASE("Hertz effective moduli of two different materials", "[dem][hertz]") {
  Material steel = test::table1();
  steel.shear_modulus = 79e9;
  steel.poisson_ratio = 0.29;
  const Material sand = test::table1();
  const PairMaterial pm = mix(sand, steel);
  CHECK(rel_err(pm.e_star, test::e_star(sand, steel)) < 1e-14);
  CHECK(rel_err(pm.g_star, test::g_star(sand, steel)) < 1e-14);
}

// Two spheres held at a fixed overlap, one translated tangentially at a
// prescribed speed: before slip the shear force is k_s times the tangential
// displacement (Mindlin's no-slip stiffness at constant normal force) and
// opposes it.
TEST_CASE("Incremental shear force equals k_s times the tangential displacement", "[dem][hertz]") {
  test::ThreadCount one_thread(1);
  const double ra = 0.1, rb = 0.06;
  Simulation sim;
  const auto m = sim.materials.add(test::table1(0.5));
  const double u = 1e-4 * rb;
  const double vt = 1e-3; // [m/s]
  sim.particles.add(0, {0, 0, 0}, ra, 2650, m);
  sim.particles.add(1, {ra + rb - u, 0, 0}, rb, 2650, m, {0, vt, 0});
  sim.particles.fixed[0] = sim.particles.fixed[1] = 1;
  sim.neighbor_search().set_skin(0.05 * rb);
  const double dt = 1e-6;
  sim.set_time_step(dt);
  sim.initialise();
  const std::size_t steps = 100;
  sim.run(steps);

  const std::size_t j = sim.particles.find(1);
  const double s = vt * dt * static_cast<double>(steps); // tangential displacement of b
  const double r_star = ra * rb / (ra + rb);
  const double ks = 8 * test::g_star(test::table1(), test::table1()) * std::sqrt(r_star * u);
  const double fn = 4.0 / 3.0 * test::e_star(test::table1(), test::table1()) * std::sqrt(r_star) *
                    std::pow(u, 1.5);
  REQUIRE(ks * s < 0.5 * 0.5 * fn); // still far from the Coulomb limit
  // The normal turns with the displacement, so the total force has a y-part
  // F_n s/|d| from the normal force; split the force along the current normal.
  const std::size_t i = sim.particles.find(0);
  const Vec3 d = sim.particles.x[j] - sim.particles.x[i];
  const Vec3 n = d / norm(d);
  const Vec3 f = sim.particles.f[j];
  const Vec3 ft = f - dot(f, n) * n;
  INFO("shear force " << ft.y << " N, k_s s = " << ks * s << " N");
  // Overlap and k_s change only at second order in s/(Ra+Rb) ~ 1e-9.
  CHECK(rel_err(dot(f, n), fn) < 1e-8);
  CHECK(rel_err(-ft.y, ks * s) < 1e-6);
  CHECK(std::abs(ft.x) < 1e-6 * ks * s);
  CHECK(std::abs(ft.z) < 1e-6 * ks * s);
}
