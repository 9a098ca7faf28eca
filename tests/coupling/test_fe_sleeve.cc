// The particle-sleeve exchange of coupling/fe_sleeve.h, checked against
// mechanics that owes nothing to the code: Newton's third law for forces and
// moments (to round-off), the Hertz force of a sphere on a flat surface (the
// closed form written out here), conservation of energy of an undamped
// particle bouncing inside a pressurised sleeve, and the closest-point
// geometry against brute force.

#include "coupling/fe_sleeve.h"
#include "coupling/sleeve_facets.h"
#include "dem/simulation.h"
#include "sleeve_support.h"

#include <catch2/catch.hpp>

#include <cmath>
#include <numbers>
#include <random>

using namespace cemdem;
using namespace cemdem::test;

namespace {

// 1/E* = (1 - nu1^2)/E1 + (1 - nu2^2)/E2; F = 4/3 E* sqrt(R) U^1.5 for a
// sphere of radius R on a flat surface.
double hertz_force(const Material& a, const Material& b, double radius, double overlap) {
  const double inv = (1 - a.poisson_ratio * a.poisson_ratio) / a.youngs_modulus() +
                     (1 - b.poisson_ratio * b.poisson_ratio) / b.youngs_modulus();
  return 4.0 / 3.0 / inv * std::sqrt(radius) * std::pow(overlap, 1.5);
}

// The triangles the sleeve's contacts are found on: each cell split in two.
std::vector<Facet> facets_of(const membrane::Membrane& m) {
  std::vector<std::array<unsigned, 4>> cells(m.n_cells());
  for (unsigned c = 0; c < m.n_cells(); ++c)
    cells[c] = m.cell_nodes(c);
  return split_cells(cells);
}

} // namespace

TEST_CASE("closest point on a triangle agrees with dense sampling", "[fe_sleeve]") {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int trial = 0; trial < 100; ++trial) {
    const Vec3 a{u(rng), u(rng), u(rng)}, b{u(rng), u(rng), u(rng)}, c{u(rng), u(rng), u(rng)};
    const Vec3 p{2 * u(rng), 2 * u(rng), 2 * u(rng)};
    const ClosestPoint cp = closest_point_on_triangle(p, a, b, c);
    CHECK(cp.w[0] + cp.w[1] + cp.w[2] == Approx(1.0).epsilon(1e-14));
    for (double w : cp.w)
      CHECK(w >= -1e-14);
    const Vec3 q = cp.w[0] * a + cp.w[1] * b + cp.w[2] * c;
    CHECK(norm(q - cp.point) < 1e-14);
    // No sampled point of the triangle is closer.
    double best = std::numeric_limits<double>::max();
    constexpr int n = 80;
    for (int i = 0; i <= n; ++i)
      for (int j = 0; i + j <= n; ++j) {
        const double s = double(i) / n, t = double(j) / n;
        best = std::min(best, norm2(p - ((1 - s - t) * a + s * b + t * c)));
      }
    CHECK(cp.distance2 <= best * (1 + 1e-12));
    CHECK(std::sqrt(best) - std::sqrt(cp.distance2) < 0.05);
  }
}

TEST_CASE("a sphere pressed into the sleeve: equal and opposite forces and moments, Hertz force",
          "[fe_sleeve]") {
  MaterialTable materials;
  const Material g = grain_material();
  Material w = g;
  w.name = "wall";
  w.shear_modulus = 80e9; // a stiff sleeve surface
  w.poisson_ratio = 0.3;
  const auto mg = materials.add(g), mw = materials.add(w);
  FeSleeve sleeve(sleeve_parameters(1.0, 1.0, 16, 8), mw, FeSleeveSettings{});
  const auto& x = sleeve.membrane().positions();
  const unsigned cell = 4 * 16 + 3;
  const auto cn = sleeve.membrane().cell_nodes(cell);
  const Vec3 x0 = to_vec3(x[cn[0]]), x1 = to_vec3(x[cn[1]]), x3 = to_vec3(x[cn[3]]);
  const Vec3 inward = cross(x3 - x0, x1 - x0) / norm(cross(x3 - x0, x1 - x0));
  const double r = 0.05, overlap = 2e-4;

  struct Where {
    const char* name;
    Vec3 surface_point; // where the sphere touches
    Vec3 normal;        // from the surface to the centre
  };
  const Vec3 bottom = to_vec3(x[sleeve.membrane().node(5, 0)]);
  // Straight below an end-ring node: the one direction from inside the
  // sleeve whose closest feature is a vertex (every other feature seen from
  // inside the cylinder is concave).
  const Vec3 below{0, 0, -1};
  const Where cases[] = {
      {"interior", (x0 + x1 + x3) / 3.0, inward},
      {"edge", 0.5 * (x0 + x3), inward},
      {"vertex (end ring)", bottom, below},
  };
  for (const Where& c : cases) {
    SECTION(c.name) {
      Particles p;
      const Vec3 centre = c.surface_point + (r - overlap) * c.normal;
      p.add(1, centre, r, g.density, mg, Vec3{0.3, -0.2, 0.5}, Vec3{1.0, 2.0, -3.0});
      EnergyTally tally;
      sleeve.add_forces(p, materials, 1e-5, tally);
      REQUIRE(sleeve.contacts() == 1);
      const Vec3 f = p.f[0];
      // Hertz: the normal part for the given overlap.
      CHECK(dot(f, c.normal) == Approx(hertz_force(g, w, r, overlap)).epsilon(1e-9));
      // The sliding and spinning sphere has a tangential force too, so the
      // moment balance is not trivially satisfied.
      CHECK(norm(f - dot(f, c.normal) * c.normal) > 1e-6 * norm(f));
      Vec3 sum, moment = cross(centre, f) + p.t[0];
      const auto& nf = sleeve.nodal_forces();
      for (std::size_t n = 0; n < nf.size(); ++n) {
        sum += to_vec3(nf[n]);
        moment += cross(to_vec3(x[n]), to_vec3(nf[n]));
      }
      CHECK(norm(sum + f) <= 1e-13 * norm(f));
      CHECK(norm(moment) <= 1e-12 * norm(f) * norm(centre));
      CHECK(norm(sleeve.force() + f) <= 1e-13 * norm(f));
    }
  }
}

// A grain that bulges the sleeve outward sits in a pocket, its centre beyond
// the planes of the flat facets around it, and touches their edges and
// vertices at the pocket's rim from inside. Geometry bounds the answer: no
// contact can be deeper than r - d_min, d_min the distance from the centre to
// the nearest point of the sleeve, so each of the (at most four) contacts
// pushes with at most the Hertz force of that overlap. Read as penetration of
// the flat facets, the rim would claim r + d instead, ~60 times the force.
TEST_CASE("a grain in an outward pocket of the sleeve feels the rim, not a penetration",
          "[fe_sleeve]") {
  MaterialTable materials;
  const Material g = grain_material();
  Material w = g;
  w.name = "wall";
  const auto mg = materials.add(g), mw = materials.add(w);
  FeSleeve sleeve(sleeve_parameters(1.0, 1.0, 16, 8), mw, FeSleeveSettings{});
  membrane::Membrane& m = sleeve.membrane();
  // The pocket: node (4, 4) pushed 0.3 m radially outward.
  membrane::Membrane::State st = m.state();
  const unsigned apex = m.node(4, 4);
  const Vec3 a0 = to_vec3(st.x[apex]);
  const Vec3 radial = Vec3{a0.x, a0.y, 0} / std::hypot(a0.x, a0.y);
  const Vec3 moved = a0 + 0.3 * radial;
  st.x[apex] = {moved.x, moved.y, moved.z};
  m.set_state(st);
  // The centre 0.04 m outside the undeformed cylinder, in the pocket; the
  // rim's nodes (4, 3) and (4, 5) are 0.13 m away, closer than the radius.
  const double r = 0.15;
  const Vec3 centre = a0 + 0.04 * radial;
  const auto& x = m.positions();
  double d_min = std::numeric_limits<double>::max();
  std::size_t behind_rim = 0;
  for (unsigned c = 0; c < m.n_cells(); ++c) {
    const auto n = m.cell_nodes(c);
    for (const auto& tri : {std::array<unsigned, 3>{n[0], n[1], n[3]}, {n[0], n[3], n[2]}}) {
      const Vec3 a = to_vec3(x[tri[0]]), b = to_vec3(x[tri[1]]), cc = to_vec3(x[tri[2]]);
      const ClosestPoint cp = closest_point_on_triangle(centre, a, b, cc);
      d_min = std::min(d_min, std::sqrt(cp.distance2));
      const bool on_face = cp.w[0] > 0 && cp.w[1] > 0 && cp.w[2] > 0;
      behind_rim += cp.distance2 < r * r && !on_face && dot(centre - a, cross(cc - a, b - a)) < 0;
    }
  }
  REQUIRE(behind_rim > 0); // the configuration has the rim case
  REQUIRE(d_min < r);
  Particles p;
  p.add(1, centre, r, g.density, mg);
  EnergyTally tally;
  sleeve.add_forces(p, materials, 1e-5, tally);
  REQUIRE(sleeve.contacts() >= 1);
  const Vec3 f = p.f[0];
  CHECK(norm(f) > 0);
  CHECK(norm(f) <= 4 * hertz_force(g, w, r, r - d_min) * (1 + 1e-12));
  CHECK(dot(f, radial) < 0); // pushed back into the specimen
}

TEST_CASE("the neighbor list finds the closest facet that brute force finds", "[fe_sleeve]") {
  membrane::Membrane m(sleeve_parameters(1.0, 1.0, 24, 12));
  const std::vector<Facet> facets = facets_of(m);
  std::vector<std::array<double, 3>> x = m.positions();
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(0, 1);
  // Few grains are swept in one piece, many in chunks joined afterwards.
  const auto [n_grains, rounds] = GENERATE(table<int, int>({{400, 30}, {3000, 8}}));
  Particles p;
  for (GlobalId k = 0; k < static_cast<GlobalId>(n_grains); ++k) {
    const double a = 2 * std::numbers::pi * u(rng), rho = 0.8 + 0.25 * u(rng);
    p.add(k, {rho * std::cos(a), rho * std::sin(a), 1.2 * u(rng) - 0.1}, 0.03 + 0.04 * u(rng), 1000,
          0);
  }
  FacetNeighbors list;
  const double skin = 0.02;
  for (int round = 0; round < rounds; ++round) {
    list.update(facets, x, p, skin);
    const std::vector<std::uint32_t>& near = list.near();
    for (std::size_t k = 0; k < p.size(); ++k) {
      const auto [begin, end] = list.of(k);
      CHECK((begin != end) == std::binary_search(near.begin(), near.end(), k));
      double brute = std::numeric_limits<double>::max(), listed = brute;
      for (const Facet& f : facets)
        brute =
            std::min(brute, closest_point_on_triangle(p.x[k], to_vec3(x[f.node[0]]),
                                                      to_vec3(x[f.node[1]]), to_vec3(x[f.node[2]]))
                                .distance2);
      const auto [first, last] = list.of(k);
      for (const std::uint32_t* f = first; f != last; ++f)
        listed = std::min(listed, closest_point_on_triangle(p.x[k], to_vec3(x[facets[*f].node[0]]),
                                                            to_vec3(x[facets[*f].node[1]]),
                                                            to_vec3(x[facets[*f].node[2]]))
                                      .distance2);
      if (brute < p.radius[k] * p.radius[k])
        CHECK(listed == brute);
    }
    // Random motion of grains and nodes, a fraction of the skin per round.
    for (auto& xi : p.x)
      xi += 0.004 * Vec3{u(rng) - 0.5, u(rng) - 0.5, u(rng) - 0.5};
    for (auto& xn : x)
      for (double& c : xn)
        c += 0.004 * (u(rng) - 0.5);
  }
  CHECK(list.builds() > 1);
  CHECK(list.builds() < static_cast<std::size_t>(rounds));
}

// Under mpirun a rebuild may make a rank's ghost its own without changing
// which grains it holds or where they are (the grain crossed into its box):
// the ghost had no candidates, so the list must be made anew, or the grain
// passes through the sleeve unseen.
TEST_CASE("a ghost that becomes the rank's own grain gets its facets", "[fe_sleeve]") {
  membrane::Membrane m(sleeve_parameters(1.0, 1.0, 24, 12));
  const std::vector<Facet> facets = facets_of(m);
  const std::vector<std::array<double, 3>> x = m.positions();
  Particles p;
  p.add(0, {0.98, 0.0, 0.5}, 0.05, 1000, 0); // 0.03 m into the sleeve of radius 1
  p.add(1, {0.0, 0.0, 0.5}, 0.05, 1000, 0);
  p.ghost = {1, 0};
  FacetNeighbors list;
  list.update(facets, x, p, 0.02);
  {
    const auto [first, last] = list.of(0);
    REQUIRE(first == last);
  }
  p.ghost = {0, 0};
  list.update(facets, x, p, 0.02);
  CHECK(list.builds() == 2);
  const auto [first, last] = list.of(0);
  CHECK(first != last);
  CHECK(list.near() == std::vector<std::uint32_t>{0});
}

// An undamped grain bounces inside a sleeve that an internal pressure keeps
// inflated: kinetic energy of grain and sleeve + strain energy of the sleeve
// and of the contact - work of the pressure is constant. The leapfrog
// conserves it to O(dt^2); at this step the drift is below 1e-3 of the
// grain's kinetic energy.
TEST_CASE("energy of a grain bouncing on a pressurised sleeve", "[fe_sleeve]") {
  Simulation sim;
  Material g = grain_material();
  g.friction = 0;
  g.damping_normal = g.damping_shear = 0;
  g.shear_modulus = 2e7; // soft contact: a few hundred steps per impact
  const auto mg = sim.materials.add(g);
  Material w = g;
  w.name = "wall";
  const auto mw = sim.materials.add(w);
  membrane::MembraneParameters mp = sleeve_parameters(1.0, 1.0, 24, 8);
  mp.prestretch = 1.05;
  mp.model = membrane::MaterialModel::st_venant_kirchhoff; // cheaper per step than neo-Hookean
  mp.density = 20000; // a sleeve heavy enough to bounce on, not to hang in
  FeSleeveSettings settings;
  settings.pressure_ramp_time = 0;
  auto sleeve_owner = std::make_unique<FeSleeve>(mp, mw, settings);
  FeSleeve& sleeve = *sleeve_owner;
  sleeve.follow_platens(0.0, 1.0);
  sleeve.set_confining_stress(-200.0); // a negative cell pressure inflates
  sim.add_boundary(std::move(sleeve_owner));
  sim.particles.add(1, {0.5, 0.1, 0.5}, 0.1, g.density, mg, {6.0, 2.0, 0.4});
  sim.neighbor_search().set_skin(0.01);
  sim.set_time_step(2e-5);
  sim.initialise();

  // All terms at the start t_n of a step: the particle's before it, the
  // sleeve's from the step (its leapfrog-consistent kinetic energy
  // 1/2 v_{n-1/2} M v_{n+1/2}, fem_membrane/membrane.h).
  // The grain's side alone: its energy changes by the work the sleeve does
  // on it (FeSleeve::work()), which the sleeve's motion feeds in and out.
  double grain_side = 0;
  auto step_and_total = [&] {
    const EnergyBalance e = sim.energy();
    const double grain = e.kinetic_translational + e.kinetic_rotational + e.strain_boundaries;
    const double work = sleeve.sleeve_energy().pressure_work;
    grain_side = grain - sleeve.work();
    sim.step();
    const membrane::Energies s = sleeve.membrane().last_step_energies();
    return grain + s.kinetic + s.membrane + s.bending - work;
  };
  const double kinetic0 = sim.energy().kinetic_translational;
  step_and_total(); // the sleeve's first step starts its leapfrog
  const double e0 = step_and_total(), g0 = grain_side;
  double worst = 0, worst_grain = 0, sleeve_work = 0;
  std::size_t touching = 0;
  for (int n = 0; n < 20000; ++n) {
    worst = std::max(worst, std::abs(step_and_total() - e0));
    worst_grain = std::max(worst_grain, std::abs(grain_side - g0));
    sleeve_work = std::max(sleeve_work, std::abs(sleeve.work()));
    touching += sleeve.contacts();
  }
  INFO("steps in contact " << touching << ", pressure work "
                           << sleeve.sleeve_energy().pressure_work);
  REQUIRE(touching > 100); // several impacts
  INFO("largest energy drift " << worst << " J; grain's kinetic energy " << kinetic0 << " J");
  CHECK(worst < 1e-3 * kinetic0);
  INFO("largest drift of the grain's energy less the sleeve's work "
       << worst_grain << " J; the work reached " << sleeve_work << " J");
  REQUIRE(sleeve_work > 1e-2 * kinetic0); // the sleeve moves: its work is a real term
  CHECK(worst_grain < 1e-3 * kinetic0);
}

// A flat membrane of radius a under isotropic tension T (the prestretch of a
// St Venant-Kirchhoff sheet: T = S t0 with S = E/(1 - nu) (lambda^2 - 1)/2),
// clamped at its rim, with a grain of weight F resting on its centre. Away
// from the load, linear membrane theory gives the deflection
//   w(r) = F ln(a/r) / (2 pi T),
// and the mean over a circle of radius r is exactly that even for a load a
// little off the axis (the mean value property of ln|x - x0|), which is what
// the grain on the facets around the central hole is.
TEST_CASE("a pretensioned circular membrane under a central grain deflects as F ln(a/r)/(2 pi T)",
          "[fe_sleeve]") {
  Simulation sim;
  Material g = grain_material();
  g.shear_modulus = 1e6;
  g.poisson_ratio = 0.3;
  g.friction = 0;
  g.damping_normal = 0.3;
  const double weight = 0.05, radius = 0.05, gravity = 9.81;
  g.density = weight / gravity / (4.0 / 3.0 * std::numbers::pi * std::pow(radius, 3));
  const auto mg = sim.materials.add(g);
  const auto mw = sim.materials.add(g);

  membrane::MembraneParameters mp;
  mp.geometry = membrane::Geometry::annulus;
  const double a = 1.0, r_in = 0.02;
  mp.radius = a;
  mp.inner_radius = r_in;
  mp.cells_around = 32;
  mp.cells_along = 20;
  mp.model = membrane::MaterialModel::st_venant_kirchhoff;
  mp.youngs_modulus = 1e6;
  mp.poisson_ratio = 0.3;
  mp.thickness = 1e-3;
  // Only the state of rest matters: a heavy sheet (its light central nodes
  // would otherwise be flung about by the grain's landing) with about
  // critical damping of its fundamental mode.
  mp.density = 1e5;
  mp.prestretch = 1.1;
  mp.bending = false;
  mp.damping = 5;
  const double lambda2 = mp.prestretch * mp.prestretch;
  const double tension =
      mp.youngs_modulus / (1 - mp.poisson_ratio) * 0.5 * (lambda2 - 1) * mp.thickness;

  auto owner = std::make_unique<FeSleeve>(mp, mw, FeSleeveSettings{});
  FeSleeve& sleeve = *owner;
  membrane::Membrane& m = sleeve.membrane();
  // Outer edge clamped; inner edge held in its plane (which keeps the
  // tension uniform) and free to deflect.
  m.prescribe_end_ring(membrane::EndRing::top, [](double) { return membrane::Vec3{0, 0, 0}; });
  m.prescribe_end_ring(membrane::EndRing::bottom,
                       [](double) {
                         return membrane::Vec3{0, 0, 0};
                       },
                       {true, true, false});
  sim.add_boundary(std::move(owner));
  // The prestretch gives the tension the formula above says, in every
  // direction.
  for (const membrane::PointState& s : m.point_states()) {
    REQUIRE(s.N[0] == Approx(tension).epsilon(1e-9));
    REQUIRE(s.N[1] == Approx(tension).epsilon(1e-9));
  }

  // Set down touching the rim of the central hole.
  sim.particles.add(1, {0, 0, std::sqrt(radius * radius - r_in * r_in)}, radius, g.density, mg);
  sim.gravity = {0, 0, -gravity};
  sim.neighbor_search().set_skin(0.01);
  sim.set_time_step(2e-4);
  sim.initialise();
  // The grain rocks on the light nodes of the rim facet it touches; the
  // sheet answers to the mean of that force, which is the weight.
  double mean_force = 0;
  const int steps = 20000, averaged = 5000;
  for (int n = 0; n < steps; ++n) {
    sim.step();
    if (n >= steps - averaged)
      mean_force -= sleeve.force().z / averaged;
  }
  REQUIRE(sleeve.contacts() >= 1); // rim facets all round the grain: one or a few contacts
  CHECK(mean_force == Approx(weight).epsilon(0.02));
  const double f = weight;

  const auto& x = m.positions();
  const auto& x0 = m.reference_positions();
  int checked = 0;
  for (unsigned j = 1; j < m.cells_along(); ++j) {
    const double r = std::hypot(x0[m.node(0, j)][0], x0[m.node(0, j)][1]);
    if (r < 0.1 * a || r > 0.7 * a)
      continue;
    double w = 0;
    for (unsigned i = 0; i < m.cells_around(); ++i)
      w -= x[m.node(i, j)][2];
    w /= m.cells_around();
    const double exact = f * std::log(a / r) / (2 * std::numbers::pi * tension);
    INFO("r = " << r << " m: w = " << w << " m, theory " << exact << " m");
    CHECK(w == Approx(exact).epsilon(0.03));
    ++checked;
  }
  CHECK(checked >= 8);
}

// A sleeve whose stable step is far below the DEM step would crawl through
// thousands of sub-steps per step; beyond 'max sleeve steps per step' the run
// stops and says why. The stable step of a sheet is about h / c with
// c = sqrt(E / ((1 - nu^2) rho)): here h = 0.2 m, c ~ 4e5 m/s, so ~1e-7 s
// against a step of 1e-4 s.
TEST_CASE("a sleeve far too stiff for the step stops with a diagnostic", "[fe_sleeve]") {
  membrane::MembraneParameters mp = sleeve_parameters(1.0, 1.0, 32, 5);
  mp.youngs_modulus = 1.4e11;
  mp.density = 1.0;
  FeSleeveSettings settings;
  settings.max_substeps = 50;
  FeSleeve sleeve(mp, 0, settings);
  sleeve.follow_platens(0.0, 1.0);
  sleeve.set_confining_stress(100.0);
  CHECK_THROWS_WITH(sleeve.advance(0.0, 1e-4), Catch::Contains("max sleeve steps per step"));
  // Within the limit it steps.
  settings.max_substeps = 100000;
  FeSleeve patient(mp, 0, settings);
  patient.follow_platens(0.0, 1.0);
  CHECK_NOTHROW(patient.advance(0.0, 1e-5));
}
