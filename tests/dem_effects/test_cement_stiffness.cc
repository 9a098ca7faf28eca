// Cement contact stiffness (Dvorkin, Nur & Yin 1994, stiff-cement limit): a
// bonded pair's small-displacement stiffness is Hertz–Mindlin's plus the
// bond's plus the welded contact's 2 E* ξ R̄ (normal) and 8 G* ξ R̄ (shear).

#include "effects_support.h"

#include <catch2/catch.hpp>

#include <numbers>

using namespace cemdem;
using namespace cemdem::test;

namespace {

constexpr double kXi = 0.4;

HeldPairSpec bonded_pair(double xi) {
  HeldPairSpec s;
  s.bond = true;
  if (xi > 0)
    s.effects = switch_on("cement contact stiffness", xi);
  return s;
}

} // namespace

TEST_CASE("Cement contact stiffness adds 2 E* xi R̄ to the normal stiffness",
          "[effects][stiffness]") {
  ThreadCount one(1);
  const HeldPairSpec s = bonded_pair(kXi);
  HeldPair hp(s);
  const Material& m = hp.material;
  const double es = e_star(m, m), r_eff = 0.5 * s.radius;
  const double area = std::numbers::pi * s.bond_radius * s.bond_radius;
  const double f0 = dot(hp.force_on_b(), hp.normal());
  CHECK(rel_err(f0, hertz_force(es, r_eff, s.overlap)) < 1e-12); // the bond starts stress-free
  // b pulled away along n by delta in one step.
  const double delta = 1e-9;
  hp.p().v[hp.b] = (delta / s.dt) * hp.normal();
  hp.sim.step();
  const double u1 = hp.overlap();
  const double f1 = dot(hp.force_on_b(), hp.normal());
  // Hertz's part from the closed form at the two overlaps the positions give
  // (its secant; the tangent 2E*a differs by delta/(4U)), the bond's from
  // the displacement v dt it integrates.
  const double hertz = (hertz_force(es, r_eff, s.overlap) - hertz_force(es, r_eff, u1)) / delta;
  const double bond = s.kn * area;
  const double welded = 2 * es * kXi * s.bond_radius;
  const double k = (f0 - f1) / delta;
  INFO("k = " << k << " N/m; Hertz " << hertz << ", bond " << bond << ", welded " << welded);
  CHECK(rel_err(k, hertz + bond + welded) < 1e-6);
  CHECK(rel_err(hertz, 2 * es * std::sqrt(r_eff * s.overlap)) < 1e-4); // ~ the tangent
  // The bond holds it: its stiffness per unit area grew by 2 E* xi / (pi R̄).
  CHECK(rel_err(hp.law->bonds()[0].kn, s.kn + 2 * es * kXi / (std::numbers::pi * s.bond_radius)) <
        1e-12);
}

TEST_CASE("Cement contact stiffness adds 8 G* xi R̄ to the shear stiffness",
          "[effects][stiffness]") {
  ThreadCount one(1);
  for (double xi : {0.0, kXi}) {
    const HeldPairSpec s = bonded_pair(xi);
    HeldPair hp(s);
    const Material& m = hp.material;
    const double gs = g_star(m, m), r_eff = 0.5 * s.radius;
    const double area = std::numbers::pi * s.bond_radius * s.bond_radius;
    const Vec3 t{1, 0, 0}; // in the contact plane (the axis is z)
    const double delta = 1e-9;
    hp.p().v[hp.b] = (delta / s.dt) * t;
    hp.sim.step();
    const Vec3 n = hp.normal();
    const Vec3 f = hp.force_on_b();
    const double ft = norm(f - dot(f, n) * n);
    const double hertz = 8 * gs * std::sqrt(r_eff * s.overlap);
    const double want = hertz + s.ks * area + 8 * gs * xi * s.bond_radius;
    INFO("xi = " << xi << ": k_s = " << ft / delta << " N/m, expected " << want);
    CHECK(rel_err(ft / delta, want) < 1e-6);
    CHECK(dot(f, t) < 0); // against the displacement
  }
}

TEST_CASE("The welded contact goes with the bond and the time step sees it",
          "[effects][stiffness]") {
  ThreadCount one(1);
  HeldPair plain(bonded_pair(0));
  HeldPair stiff(bonded_pair(kXi));
  // The bonds' stable-step bound sees the stiffer bonds.
  CHECK(stiff.law->max_stiffness_per_mass(stiff.p(), stiff.sim.pairs()) >
        10 * plain.law->max_stiffness_per_mass(plain.p(), plain.sim.pairs()));
  // Same strength, stiffer bond: it breaks at a smaller displacement, and
  // then the pair is Hertz–Mindlin alone, as without the effect.
  HeldPairSpec s = bonded_pair(kXi);
  s.sigma_c = 1e4;
  HeldPair hp(s);
  const Vec3 n = hp.normal();
  hp.p().v[hp.b] = 1e-3 * n;
  std::size_t steps = 0;
  while (hp.law->counts().intact == 1 && steps < 100000) {
    hp.sim.step();
    ++steps;
  }
  REQUIRE(hp.law->counts().broken_normal == 1);
  hp.p().v[hp.b] = {};
  hp.sim.step();
  const Material& m = hp.material;
  CHECK(rel_err(dot(hp.force_on_b(), hp.normal()),
                hertz_force(e_star(m, m), 0.5 * s.radius, hp.overlap())) < 1e-9);
}
