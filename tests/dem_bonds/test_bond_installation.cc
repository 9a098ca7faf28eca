// Installing bonds on a 5,000-particle packing from a cement
// content; the bonded fraction, the realised cement content, reproducibility,
// the cement volume of one bond against an independent quadrature, and the
// bad input.

#include "base/error.h"
#include "dem/bond_installation.h"
#include "dem/bonded_law.h"
#include "dem/packing.h"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <functional>
#include <memory>
#include <numbers>
#include <set>
#include <utility>

using namespace cemdem;

namespace {

constexpr double kPi = std::numbers::pi;

const Packing& packing5000() {
  static const Packing pk = [] {
    PackingOptions o;
    o.particles = 5000;
    o.seed = 7;
    return build_packing(o);
  }();
  return pk;
}

std::unique_ptr<Simulation> make_sim(const Packing& pk) {
  auto sim = std::make_unique<Simulation>();
  Material m; // Table 1 defaults
  const auto mat = sim->materials.add(m);
  add_to_particles(pk, sim->particles, mat);
  sim->domain = pk.domain;
  sim->neighbor_search().set_skin(0.01);
  sim->set_pair_interaction(std::make_unique<BondedHertzMindlinLaw>());
  return sim;
}

BondInstallationOptions base_options() {
  BondInstallationOptions o;
  o.radius_mode = BondInstallationOptions::Radius::absolute;
  o.kn = 5e8 / (kPi * 0.04 * 0.04);
  o.ks = 1e9 / (kPi * 0.04 * 0.04);
  o.radius = 0.04;
  o.seed = 12345;
  return o;
}

// Cement of one bond by quadrature, written independently of the code: at
// distance r from the axis, the cylinder between the centres lies outside both
// spheres over the length d - sqrt(Ra² - r²) - sqrt(Rb² - r²) (gap >= 0).
double cement_volume_quadrature(double rbar, double ra, double rb, double d) {
  const int n = 20000; // Simpson, even
  const double h = rbar / n;
  auto f = [&](double r) {
    return 2 * kPi * r * (d - std::sqrt(ra * ra - r * r) - std::sqrt(rb * rb - r * r));
  };
  double s = f(0) + f(rbar);
  for (int k = 1; k < n; ++k)
    s += (k % 2 ? 4 : 2) * f(k * h);
  return s * h / 3;
}

double rel_err(double got, double want) {
  return std::abs(got - want) / std::abs(want);
}

} // namespace

TEST_CASE("Cement volume of a bond against quadrature; the mean-field mass balance",
          "[bonds][cement]") {
  const double cases[][4] = {{0.04, 0.1, 0.1, 0.2},
                             {0.05, 0.1, 0.08, 0.18},
                             {0.079, 0.1, 0.08, 0.181},
                             {0.02, 0.1, 0.12, 0.2205}};
  for (const auto& c : cases) {
    INFO("R̄ " << c[0] << " Ra " << c[1] << " Rb " << c[2] << " d " << c[3]);
    CHECK(rel_err(bond_cement_volume(c[0], c[1], c[2], c[3]),
                  cement_volume_quadrature(c[0], c[1], c[2], c[3])) < 1e-8);
  }
  // Slender bonds between touching equal spheres: V ≈ (π/2) R̄⁴/R.
  CHECK(rel_err(bond_cement_volume(1e-3, 0.1, 0.1, 0.2), kPi / 2 * 1e-12 / 0.1) < 1e-4);
  // Overlap: the volume shrinks continuously to 0 as the overlap swallows the bond.
  CHECK(bond_cement_volume(0.005, 0.1, 0.1, 0.2 - 1e-3) == 0.0);
  CHECK(bond_cement_volume(0.04, 0.1, 0.1, 0.2 - 1e-6) < bond_cement_volume(0.04, 0.1, 0.1, 0.2));
  CHECK(bond_cement_volume(0.04, 0.1, 0.1, 0.2 - 1e-9) ==
        Approx(bond_cement_volume(0.04, 0.1, 0.1, 0.2)).epsilon(1e-6));

  // Mean field (paper §4): 5 % by mass, D50 = 0.205 m, CN = 6.
  const double d50 = 0.205, cn = 6, cc = 0.05;
  const double rbar = bond_radius_for_cement_content(cc, d50, cn);
  const double vb = cement_volume_quadrature(rbar, d50 / 2, d50 / 2, d50);
  const double cc_check = (cn / 2) * vb * 3.15 / (2.65 * kPi * d50 * d50 * d50 / 6);
  CHECK(rel_err(cc_check, cc) < 1e-8);
  CHECK(rbar < d50 / 2);
  // Half the cement needs a smaller bond; an impossible content throws.
  CHECK(bond_radius_for_cement_content(0.025, d50, cn) < rbar);
  // At R̄ = D50/2 a bond holds (2π/3)(D50/2)³: cc_max = 3 (1/2) 3.15/2.65 = 1.78.
  CHECK_THROWS_AS(bond_radius_for_cement_content(1.8, d50, cn), Error);
  CHECK_NOTHROW(bond_radius_for_cement_content(1.7, d50, cn));
  CHECK_THROWS_AS(bond_radius_for_cement_content(-0.01, d50, cn), Error);
}

namespace {
void installation_fraction_and_cement(const Packing& pk);
void installation_mean_field(const Packing& pk);
void installation_reproducible(const Packing& pk);
void installation_bad_input(const Packing& pk);
void installation_from_pieces(const Packing& pk);
} // namespace

// One test case with sections, so that ctest's one process per test case
// builds the packing (~25 s) once.
TEST_CASE("Bond installation on a 5,000-particle packing", "[bonds][installation]") {
  const Packing& pk = packing5000();
  SECTION("fraction f and cement content 1/2.5/5 %") {
    installation_fraction_and_cement(pk);
  }
  SECTION("mean-field bond radius (D50, CN)") {
    installation_mean_field(pk);
  }
  SECTION("reproducible; the choice depends on the seed") {
    installation_reproducible(pk);
  }
  SECTION("bad input throws a clear Error and installs nothing") {
    installation_bad_input(pk);
  }
  SECTION("the pieces a distributed installation makes its choices from") {
    installation_from_pieces(pk);
  }
}

namespace {

void installation_fraction_and_cement(const Packing& pk) {
  REQUIRE(pk.x.size() == 5000);
  // One bond radius, fixed from 5 % at f = 1 on the specimen; then f = 0.5 and
  // 0.2 give 2.5 and 1 % (paper §4).
  double rbar5 = 0;
  {
    auto sim = make_sim(pk);
    sim->neighbor_search().build(sim->particles, sim->domain, sim->pairs());
    rbar5 = calibrate_bond_radius(*sim, 0.0, 0.05);
  }
  const double cases[][2] = {{0.05, 1.0}, {0.025, 0.5}, {0.01, 0.2}};
  std::size_t candidates = 0;
  for (const auto& c : cases) {
    const double cc = c[0], f = c[1];
    auto sim = make_sim(pk);
    BondParameters bp;
    bp.install = true;
    bp.cement_content = cc;
    bp.fraction = f;
    bp.seed = 2024;
    bp.stiffness_unit = "per bond"; // Table 1 read as N/m: the conversion is checked
    const BondInstallationOptions o = resolve_bond_options(bp, *sim);
    // The bond radius is the same for every cement content.
    CHECK(rel_err(o.radius, rbar5) < 1e-12);
    // Table 1 stiffness per bond: k̄ Ā = 5e8 and 1e9 N/m.
    CHECK(rel_err(o.kn * kPi * o.radius * o.radius, 5e8) < 1e-12);
    CHECK(rel_err(o.ks * kPi * o.radius * o.radius, 1e9) < 1e-12);
    const BondInstallationReport rep = install_bonds(*sim, o);
    if (candidates == 0)
      candidates = rep.candidates;
    CHECK(rep.candidates == candidates);
    const double realised = realised_cement_content(*sim);
    INFO("cc " << cc << ", f " << f << ": R̄ = " << o.radius << " m, " << rep.installed << " of "
               << rep.candidates << " contacts bonded (CN " << rep.coordination
               << "), realised cement content " << realised);
    CHECK(std::abs(rep.fraction - f) <= 0.01 * f);
    CHECK(rel_err(realised, cc) < 0.01);
    CHECK(rel_err(rep.cement_content, realised) < 1e-14);
    const BondCounts n = dynamic_cast<BondedHertzMindlinLaw&>(sim->pair_interaction()).counts();
    CHECK(n.intact == rep.installed);
    // The bonds changed the stable step; it is what the simulation reports now.
    CHECK(rep.stable_time_step == sim->stable_time_step());
    CHECK(rep.stable_time_step < sim->rayleigh_time_step());
  }
}

void installation_mean_field(const Packing& pk) {
  // The paper's recipe: R̄ from D50 and the coordination number. On this
  // polydisperse, slightly compressed packing its realised content is reported;
  // the specimen calibration (above) is the exact one.
  auto sim = make_sim(pk);
  BondParameters bp;
  bp.install = true;
  bp.cement_content = 0.05;
  bp.calibration = "mean field";
  const BondInstallationOptions o = resolve_bond_options(bp, *sim);
  install_bonds(*sim, o);
  const double realised = realised_cement_content(*sim);
  INFO("mean field: R̄ = " << o.radius << " m, D50 = " << median_diameter_by_mass(sim->particles)
                          << " m, realised cement content " << realised << " for 0.05");
  CHECK(realised > 0.04);
  CHECK(realised < 0.06);
}

void installation_reproducible(const Packing& pk) {
  auto bonded_set = [&](std::uint64_t seed, bool reverse_order) {
    auto sim = make_sim(pk);
    if (reverse_order) {
      // Another local order of the same particles.
      std::vector<std::size_t> order(sim->particles.size());
      for (std::size_t k = 0; k < order.size(); ++k)
        order[k] = order.size() - 1 - k;
      sim->particles.reorder(order);
    }
    BondInstallationOptions o = base_options();
    o.fraction = 0.3;
    o.seed = seed;
    install_bonds(*sim, o);
    std::set<std::pair<GlobalId, GlobalId>> s;
    bool oriented = true;
    for (const Bond& b : dynamic_cast<BondedHertzMindlinLaw&>(sim->pair_interaction()).bonds()) {
      oriented = oriented && b.gid_a < b.gid_b;
      s.insert({b.gid_a, b.gid_b});
    }
    CHECK(oriented);
    return s;
  };
  const auto a = bonded_set(1, false), b = bonded_set(1, true), c = bonded_set(2, false);
  CHECK(a == b);
  CHECK(a != c);
  CHECK(a.size() == c.size());
}

void installation_from_pieces(const Packing& pk) {
  // distributed/bond_installation.cc makes the serial choices from the
  // candidates' ids and geometry and the grains' radii alone, and puts the
  // k-th chosen candidate by ids at store index k: with the particles in id
  // order (as a distributed run keeps them), the serial installation must
  // give exactly that.
  auto sim = make_sim(pk);
  sim->neighbor_search().set_sort_interval(0);
  sim->neighbor_search().build(sim->particles, sim->domain, sim->pairs());
  REQUIRE(std::is_sorted(sim->particles.id.begin(), sim->particles.id.end()));
  const double gap = 0.002; // [m]
  const std::vector<BondCandidate> cand = bond_candidates(*sim, gap);
  std::vector<CandidateGeometry> geo;
  for (const BondCandidate& c : cand)
    geo.push_back(candidate_geometry(*sim, c));
  const double rbar = calibrate_bond_radius(geo, grain_volume(sim->particles.radius), 0.04);
  CHECK(rbar == calibrate_bond_radius(*sim, gap, 0.04));

  const std::vector<std::size_t> all = chosen_candidates(cand.size(), 1.0, 5);
  REQUIRE(all.size() == cand.size());
  for (std::size_t k = 0; k < all.size(); ++k)
    CHECK(all[k] == k);
  BondInstallationOptions o = base_options();
  o.radius = rbar;
  o.gap_tolerance = gap;
  o.fraction = 0.4;
  o.seed = 99;
  const std::vector<std::size_t> chosen = chosen_candidates(cand.size(), o.fraction, o.seed);
  CHECK(chosen.size() ==
        static_cast<std::size_t>(std::llround(0.4 * static_cast<double>(cand.size()))));
  CHECK(std::adjacent_find(chosen.begin(), chosen.end(), std::greater_equal<>()) == chosen.end());
  const BondInstallationReport rep = install_bonds(*sim, o);
  CHECK(rep.candidates == cand.size());
  const auto& bonds = dynamic_cast<BondedHertzMindlinLaw&>(sim->pair_interaction()).bonds();
  REQUIRE(bonds.size() == chosen.size());
  double volume = 0;
  for (std::size_t k = 0; k < chosen.size(); ++k) {
    const BondCandidate& c = cand[chosen[k]];
    CHECK(bonds[k].gid_a == c.a);
    CHECK(bonds[k].gid_b == c.b);
    const CandidateGeometry& g = geo[chosen[k]];
    volume += bond_cement_volume(bond_radius(o, c.a, c.b, g.ra, g.rb), g.ra, g.rb, g.dist);
  }
  CHECK(volume == rep.cement_volume);
}

void installation_bad_input(const Packing& pk) {
  auto expect_error = [&](BondInstallationOptions o, const std::string& word) {
    auto sim = make_sim(pk);
    INFO("expects a message with '" << word << "'");
    try {
      install_bonds(*sim, o);
      FAIL("no error");
    } catch (const Error& e) {
      CHECK_THAT(e.what(), Catch::Contains(word));
    }
    CHECK(dynamic_cast<BondedHertzMindlinLaw&>(sim->pair_interaction()).bonds().empty());
  };
  BondInstallationOptions o = base_options();
  o.sigma_c = 0;
  expect_error(o, "normal strength");
  o = base_options();
  o.tau_c = -1;
  expect_error(o, "shear strength");
  o = base_options();
  o.kn = 0;
  expect_error(o, "normal stiffness");
  o = base_options();
  o.ks = -5;
  expect_error(o, "shear stiffness");
  o = base_options();
  o.fraction = 1.5;
  expect_error(o, "fraction");
  o.fraction = -0.1;
  expect_error(o, "fraction");
  o = base_options();
  o.radius = 0.2; // wider than every sphere of the packing
  expect_error(o, "larger than the smaller sphere");
  o = base_options();
  o.radius_mode = BondInstallationOptions::Radius::multiplier;
  o.radius_multiplier = 1.2;
  expect_error(o, "radius multiplier");
  o = base_options();
  o.gap_tolerance = 0.05; // above the 0.01 m skin
  expect_error(o, "skin");

  // A cement content that would need bonds wider than the particles.
  {
    auto sim = make_sim(pk);
    BondParameters bp;
    bp.install = true;
    bp.cement_content = 0.05;
    bp.fraction = 0.01; // 5 % on 1 % of the contacts
    CHECK_THROWS_WITH(resolve_bond_options(bp, *sim), Catch::Contains("wider than the particles"));
  }
  // Before a packing exists.
  {
    Simulation sim;
    sim.set_pair_interaction(std::make_unique<BondedHertzMindlinLaw>());
    CHECK_THROWS_WITH(install_bonds(sim, base_options()), Catch::Contains("no packing"));
    CHECK_THROWS_WITH(realised_cement_content(sim), Catch::Contains("no packing"));
  }
  // With the unbonded law.
  {
    auto sim = make_sim(pk);
    sim->set_pair_interaction(std::make_unique<HertzMindlinLaw>());
    CHECK_THROWS_WITH(install_bonds(*sim, base_options()), Catch::Contains("carries no bonds"));
  }
}

} // namespace
