#include "dem/bond_installation.h"

#include "base/error.h"
#include "base/parameters.h"
#include "dem/effects/registry.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <random>
#include <sstream>
#include <unordered_map>
#include <utility>

namespace cemdem {

namespace {

constexpr double kPi = std::numbers::pi;

std::string num(double v) {
  std::ostringstream s;
  s.precision(6);
  s << v;
  return s.str();
}

// Cement on the side of one sphere: the cylinder of radius rbar from the centre
// to the contact plane at distance h, minus the sphere inside it.
double half_volume(double rbar, double r, double h) {
  h = std::max(h, 0.0);
  const double cyl = kPi * rbar * rbar * h;
  const double cap = std::pow(std::max(r * r - rbar * rbar, 0.0), 1.5);
  double inside;
  if (h >= r) {
    inside = 2.0 * kPi / 3.0 * (r * r * r - cap);
  } else {
    const double r0sq = r * r - h * h;
    if (rbar * rbar <= r0sq)
      inside = cyl; // the grain fills the cylinder on this side
    else
      inside = kPi * r0sq * h + 2.0 * kPi / 3.0 * (h * h * h - cap);
  }
  return std::max(cyl - inside, 0.0);
}

// `what`: the task that needs the bonds, for the message.
const BondCarrier& bond_carrier(const Simulation& sim, const char* what) {
  const BondCarrier* law = sim.pair_interaction().bond_carrier();
  if (!law)
    throw Error(std::string(what) + ": the pair law '" + sim.pair_interaction().name() +
                "' carries no bonds");
  return *law;
}
BondCarrier& bond_carrier(Simulation& sim) {
  bond_carrier(std::as_const(sim), "bond installation");
  return *sim.pair_interaction().bond_carrier();
}

void require_packing(const Simulation& sim, const char* what) {
  if (sim.particles.empty())
    throw Error(std::string(what) + ": no packing exists yet (the simulation has no particles)");
}

// Centre distance of each candidate.
double pair_distance(const Simulation& sim, std::size_t q) {
  const PairList& pl = sim.pairs();
  return norm(sim.domain.minimum_image(sim.particles.x[pl.j[q]] - sim.particles.x[pl.i[q]]));
}

void refresh_pairs(Simulation& sim) {
  sim.neighbor_search().build(sim.particles, sim.domain, sim.pairs());
}

} // namespace

double bond_cement_volume(double bond_radius, double ra, double rb, double dist) {
  const double half_gap = 0.5 * (dist - ra - rb);
  return half_volume(bond_radius, ra, ra + half_gap) + half_volume(bond_radius, rb, rb + half_gap);
}

double cement_content_mean_field(double bond_radius, double d50, double cn,
                                 const CementProperties& c) {
  const double r = 0.5 * d50;
  const double vb = bond_cement_volume(bond_radius, r, r, d50);
  return 0.5 * cn * vb * c.specific_gravity_cement /
         (c.specific_gravity_grains * kPi * d50 * d50 * d50 / 6.0);
}

double bond_radius_for_cement_content(double cc, double d50, double cn, const CementProperties& c) {
  if (!(cc > 0))
    throw Error("cement content must be positive, got " + num(cc));
  if (!(d50 > 0) || !(cn > 0))
    throw Error("cement content: D50 and the coordination number must be positive (D50 = " +
                num(d50) + " m, CN = " + num(cn) + ")");
  double lo = 0, hi = 0.5 * d50;
  const double cmax = cement_content_mean_field(hi, d50, cn, c);
  if (cc > cmax)
    throw Error("cement content " + num(cc) + " needs bonds wider than the particles: at " +
                "CN = " + num(cn) + " bonds as wide as the D50 grains hold only " + num(cmax));
  for (int it = 0; it < 200 && hi - lo > 1e-15 * d50; ++it) {
    const double mid = 0.5 * (lo + hi);
    (cement_content_mean_field(mid, d50, cn, c) < cc ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

double grain_volume(std::span<const double> radii) {
  double v = 0;
  for (double r : radii)
    v += 4.0 / 3.0 * kPi * r * r * r;
  return v;
}

double median_diameter_by_mass(const Particles& p) {
  return median_diameter_by_mass(p.radius);
}

double median_diameter_by_mass(std::span<const double> radii) {
  if (radii.empty())
    throw Error("median diameter: no particles");
  std::vector<double> r(radii.begin(), radii.end());
  std::sort(r.begin(), r.end());
  double total = 0;
  for (double v : r)
    total += v * v * v;
  double cum = 0;
  for (double v : r) {
    cum += v * v * v;
    if (cum >= 0.5 * total)
      return 2.0 * v;
  }
  return 2.0 * r.back();
}

void validate(const BondInstallationOptions& o) {
  auto positive = [](double v, const std::string& what, const std::string& unit) {
    if (!(v > 0) || !std::isfinite(v))
      throw Error("bonds: " + what + " must be positive, got " + num(v) + " " + unit);
  };
  positive(o.kn, "normal stiffness per unit area", "Pa/m");
  positive(o.ks, "shear stiffness per unit area", "Pa/m");
  positive(o.sigma_c, "normal strength", "Pa");
  positive(o.tau_c, "shear strength", "Pa");
  if (!(o.moment_factor >= 0 && o.moment_factor <= 1))
    throw Error("bonds: moment contribution factor must lie in [0, 1], got " +
                num(o.moment_factor));
  if (!(o.fraction >= 0 && o.fraction <= 1))
    throw Error("bonds: bonded fraction must lie in [0, 1], got " + num(o.fraction));
  if (!(o.gap_tolerance >= 0) || !std::isfinite(o.gap_tolerance))
    throw Error("bonds: gap tolerance must be >= 0, got " + num(o.gap_tolerance) + " m");
  if (o.radius_mode == BondInstallationOptions::Radius::multiplier) {
    if (!(o.radius_multiplier > 0 && o.radius_multiplier <= 1))
      throw Error("bonds: radius multiplier must lie in (0, 1] (a bond no wider than the "
                  "smaller sphere), got " +
                  num(o.radius_multiplier));
  } else {
    positive(o.radius, "bond radius", "m");
  }
}

std::vector<BondCandidate> bond_candidates(const Simulation& sim, double gap_tolerance) {
  const Particles& p = sim.particles;
  const PairList& pl = sim.pairs();
  std::vector<BondCandidate> c;
  for (std::size_t q = 0; q < pl.size(); ++q) {
    if (pl.state[q].bond >= 0)
      continue;
    const std::uint32_t i = pl.i[q], j = pl.j[q];
    const double gap = pair_distance(sim, q) - p.radius[i] - p.radius[j];
    if (gap < gap_tolerance) // touching pairs have gap < 0
      c.push_back({std::min(p.id[i], p.id[j]), std::max(p.id[i], p.id[j]), q});
  }
  std::sort(c.begin(), c.end(), [](const BondCandidate& u, const BondCandidate& v) {
    return u.a != v.a ? u.a < v.a : u.b < v.b;
  });
  return c;
}

CandidateGeometry candidate_geometry(const Simulation& sim, const BondCandidate& c) {
  const PairList& pl = sim.pairs();
  return {sim.particles.radius[pl.i[c.pair]], sim.particles.radius[pl.j[c.pair]],
          pair_distance(sim, c.pair)};
}

std::vector<std::size_t> chosen_candidates(std::size_t n, double fraction, std::uint64_t seed) {
  std::vector<std::size_t> k(n);
  for (std::size_t q = 0; q < n; ++q)
    k[q] = q;
  // Fisher–Yates on mt19937_64: portable, unlike std::shuffle.
  std::mt19937_64 rng(seed);
  for (std::size_t m = n; m > 1; --m) {
    const std::size_t r = static_cast<std::size_t>(rng() % static_cast<std::uint64_t>(m));
    std::swap(k[m - 1], k[r]);
  }
  const std::size_t take =
      static_cast<std::size_t>(std::llround(fraction * static_cast<double>(n)));
  k.resize(std::min(take, n));
  std::sort(k.begin(), k.end());
  return k;
}

double bond_radius(const BondInstallationOptions& o, GlobalId a, GlobalId b, double ra, double rb) {
  const double rmin = std::min(ra, rb);
  const double rbar = o.radius_mode == BondInstallationOptions::Radius::multiplier
                          ? o.radius_multiplier * rmin
                          : o.radius;
  if (rbar > rmin)
    throw Error("bond installation: bond radius " + num(rbar) +
                " m is larger than the smaller sphere (radius " + num(rmin) + " m) of particles " +
                std::to_string(a) + " and " + std::to_string(b));
  return rbar;
}

Bond new_bond(const BondInstallationOptions& o, GlobalId a, GlobalId b, double ra, double rb,
              const Vec3& d) {
  Bond bond;
  bond.gid_a = a;
  bond.gid_b = b;
  bond.set_radius(bond_radius(o, a, b, ra, rb));
  bond.kn = o.kn;
  bond.ks = o.ks;
  bond.sigma_c = o.sigma_c;
  bond.tau_c = o.tau_c;
  bond.moment_factor = o.moment_factor;
  bond.n = d / norm(d);
  return bond;
}

void check_installation(const Simulation& sim, const BondInstallationOptions& o) {
  validate(o);
  require_packing(sim, "bond installation");
  bond_carrier(sim, "bond installation");
  if (o.gap_tolerance > sim.neighbor_search().skin())
    throw Error("bond installation: gap tolerance " + num(o.gap_tolerance) +
                " m exceeds the Verlet skin " + num(sim.neighbor_search().skin()) +
                " m; pairs farther apart are not in the list");
}

void set_counts(BondInstallationReport& r, std::size_t candidates, std::size_t installed,
                std::size_t particles) {
  r.candidates = candidates;
  r.installed = installed;
  r.fraction = candidates ? static_cast<double>(installed) / static_cast<double>(candidates) : 0.0;
  r.coordination = 2.0 * static_cast<double>(candidates) / static_cast<double>(particles);
}

BondInstallationReport install_bonds(Simulation& sim, const BondInstallationOptions& o,
                                     const CementProperties& cem) {
  check_installation(sim, o);
  BondCarrier& law = bond_carrier(sim);
  refresh_pairs(sim);
  const Particles& p = sim.particles;
  const PairList& pl = sim.pairs();

  const std::vector<BondCandidate> all = bond_candidates(sim, o.gap_tolerance);
  std::vector<BondCandidate> cand;
  for (std::size_t k : chosen_candidates(all.size(), o.fraction, o.seed))
    cand.push_back(all[k]);

  // Build every bond first; change nothing until all are valid.
  std::vector<Bond> made;
  made.reserve(cand.size());
  double volume = 0;
  for (const BondCandidate& c : cand) {
    const std::uint32_t i = pl.i[c.pair], j = pl.j[c.pair];
    const bool a_is_i = p.id[i] == c.a;
    const std::uint32_t ia = a_is_i ? i : j, ib = a_is_i ? j : i;
    const double ra = p.radius[ia], rb = p.radius[ib];
    const Vec3 d = sim.domain.minimum_image(p.x[ib] - p.x[ia]);
    made.push_back(new_bond(o, c.a, c.b, ra, rb, d));
    volume += bond_cement_volume(made.back().radius, ra, rb, norm(d));
  }
  // The optional effects may change the new bonds (in id order, the order
  // of `made`); add_bond() checks them after that.
  if (const ActiveEffects* fx = law.effects(); fx && !fx->empty()) {
    std::vector<BondSite> sites(made.size());
    for (std::size_t k = 0; k < made.size(); ++k) {
      const std::uint32_t i = pl.i[cand[k].pair], j = pl.j[cand[k].pair];
      const bool a_is_i = p.id[i] == cand[k].a;
      const std::uint32_t ia = a_is_i ? i : j, ib = a_is_i ? j : i;
      sites[k] = {&sim.materials.pair(p.material[ia], p.material[ib]), p.radius[ia], p.radius[ib],
                  k};
    }
    fx->on_bonds_installed(made, sites, o.seed);
  }
  // The store takes the bonds in the order of the pair list, not of the ids:
  // the kernel visits the bonded pairs in list order, and a store in id order
  // (spatially random after the particles' sort) made nearly every bond a
  // cache miss. The list's order drifts only as far as the grains move.
  std::vector<std::size_t> order(made.size());
  for (std::size_t k = 0; k < order.size(); ++k)
    order[k] = k;
  std::sort(order.begin(), order.end(),
            [&](std::size_t u, std::size_t v) { return cand[u].pair < cand[v].pair; });
  law.reserve_bonds(made.size());
  for (std::size_t k : order)
    sim.pairs().state[cand[k].pair].bond = law.add_bond(made[k]);

  BondInstallationReport rep;
  set_counts(rep, all.size(), made.size(), p.size());
  rep.cement_volume = volume;
  rep.cement_content = realised_cement_content(sim, cem);
  rep.stable_time_step = sim.stable_time_step();
  return rep;
}

double realised_cement_content(const Simulation& sim, const CementProperties& c) {
  require_packing(sim, "cement content");
  const BondCarrier& law = bond_carrier(sim, "cement content");
  const Particles& p = sim.particles;
  std::unordered_map<GlobalId, std::size_t> index;
  index.reserve(p.size());
  for (std::size_t k = 0; k < p.size(); ++k)
    index.emplace(p.id[k], k);
  double v = 0;
  for (const Bond& b : law.bonds()) {
    const auto ia = index.find(b.gid_a), ib = index.find(b.gid_b);
    if (ia == index.end() || ib == index.end())
      continue;
    const double dist = norm(sim.domain.minimum_image(p.x[ib->second] - p.x[ia->second]));
    v += bond_cement_volume(b.radius, p.radius[ia->second], p.radius[ib->second], dist);
  }
  return c.specific_gravity_cement * v / (c.specific_gravity_grains * grain_volume(p.radius));
}

double calibrate_bond_radius(const Simulation& sim, double gap_tolerance, double cc,
                             const CementProperties& c) {
  require_packing(sim, "cement calibration");
  std::vector<CandidateGeometry> geo;
  for (const BondCandidate& k : bond_candidates(sim, gap_tolerance))
    geo.push_back(candidate_geometry(sim, k));
  return calibrate_bond_radius(geo, grain_volume(sim.particles.radius), cc, c);
}

double calibrate_bond_radius(std::span<const CandidateGeometry> geo, double grain_volume, double cc,
                             const CementProperties& c) {
  if (!(cc > 0))
    throw Error("cement calibration: cement content must be positive, got " + num(cc));
  if (geo.empty())
    throw Error("cement calibration: no contacts within the gap tolerance to bond");
  double rmin = std::numeric_limits<double>::max();
  for (const CandidateGeometry& g : geo)
    rmin = std::min({rmin, g.ra, g.rb});
  const double grains = c.specific_gravity_grains * grain_volume;
  auto content = [&](double rbar) {
    double v = 0;
    for (const CandidateGeometry& g : geo)
      v += bond_cement_volume(rbar, g.ra, g.rb, g.dist);
    return c.specific_gravity_cement * v / grains;
  };
  const double cmax = content(rmin);
  if (cc > cmax)
    throw Error("cement content " + num(cc) + " needs bonds wider than the particles: bonds " +
                "as wide as the smallest sphere (radius " + num(rmin) + " m) on all " +
                std::to_string(geo.size()) + " contacts hold only " + num(cmax));
  double lo = 0, hi = rmin;
  for (int it = 0; it < 200 && hi - lo > 1e-15 * rmin; ++it) {
    const double mid = 0.5 * (lo + hi);
    (content(mid) < cc ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

// ---- Parameters ------------------------------------------------------------

void declare_bond_parameters(ParameterSet& prm) {
  Subsection s(prm, "Bonds");
  prm.declare_bool("install bonds", false,
                   "Install parallel bonds (cement, Potyondy & Cundall 2004) on the contacts "
                   "when the bonding stage runs.");
  prm.declare_selection("bond radius from", "cement content",
                        "cement content|radius multiplier|radius",
                        "How the bond radius R̄ is set: from 'cement content' (one R̄ for all "
                        "bonds, the one that gives cement content / bonded fraction with all "
                        "contacts bonded), R̄ = 'radius multiplier' x min(Ra, Rb), or one "
                        "given 'radius'.");
  prm.declare_double("cement content", 0.05, 0.0, 1.0,
                     "Cement content by mass, cement over dry grains [-] (0.05 = 5 %).");
  prm.declare_selection("cement calibration", "specimen", "specimen|mean field",
                        "How R̄ follows from the cement content: 'specimen' solves the mass "
                        "balance on the actual contacts (exact), 'mean field' uses equal D50 "
                        "spheres and the coordination number (reference paper §4).");
  prm.declare_double("radius multiplier", 0.5, 0.0, 1.0,
                     "lambda in R̄ = lambda min(Ra, Rb) [-], in (0, 1].");
  prm.declare_double("radius", 0.0, 0.0, 1e300, "Bond radius R̄ for every bond [m].");
  prm.declare_selection("stiffness unit", "per area", "per bond|per area",
                        "'per area' (default): the stiffnesses are k̄ [Pa/m], PFC's parallel-bond "
                        "convention (Table 1's 5e8/1e9 read this way give the paper's modest "
                        "Vs gain; see parallel_bond.h); 'per bond': they are K [N/m], converted to "
                        "k̄ = K / (pi R̄_ref²) [Pa/m] with the bond radius of a D50 pair; "
                        "'per area': they are k̄ [Pa/m] directly.");
  prm.declare_double("normal stiffness", 5e8, 0.0, 1e300,
                     "Bond normal stiffness [N/m] ('per bond') or [Pa/m] ('per area').");
  prm.declare_double("shear stiffness", 1e9, 0.0, 1e300,
                     "Bond shear stiffness [N/m] ('per bond') or [Pa/m] ('per area').");
  prm.declare_double("normal strength", 5e6, 0.0, 1e300,
                     "Tensile strength sigma_c [Pa]: failure when -Fn/A + beta |Mb| R̄/I >= "
                     "sigma_c.");
  prm.declare_double("shear strength", 5e6, 0.0, 1e300,
                     "Shear strength tau_c [Pa]: failure when |Fs|/A + beta |Mt| R̄/J >= tau_c.");
  prm.declare_double("moment contribution factor", 1.0, 0.0, 1.0,
                     "beta in [0, 1] [-]: the share of the bending and twisting moments in the "
                     "failure stresses (PFC 5's pb_mcf). 1 (default): the full moments, as "
                     "Potyondy & Cundall (2004) and PFC 4; 0: the bond fails on its forces "
                     "alone. The moments load the bond in full either way.");
  prm.declare_double("gap tolerance", 0.0, 0.0, 1e300,
                     "Bond the pairs whose surface gap is below this [m] (0: touching only); "
                     "at most the Verlet skin.");
  prm.declare_double("bonded fraction", 1.0, 0.0, 1.0,
                     "Fraction f of the candidate contacts bonded, chosen at random [-].");
  prm.declare_integer("seed", 1, 0, std::numeric_limits<long>::max(),
                      "Seed of the random choice of bonded contacts [-].");
  prm.declare_double("cement specific gravity", 3.15, 0.0, 100.0,
                     "Specific gravity of the cement Gc [-] (Portland cement 3.15).");
  prm.declare_double("grain specific gravity", 2.65, 0.0, 100.0,
                     "Specific gravity of the grains Gs [-] (quartz 2.65).");
}

BondParameters parse_bond_parameters(ParameterSet& prm) {
  Subsection s(prm, "Bonds");
  BondParameters b;
  b.install = prm.get_bool("install bonds");
  b.radius_from = prm.get("bond radius from");
  b.cement_content = prm.get_double("cement content");
  b.calibration = prm.get("cement calibration");
  b.radius_multiplier = prm.get_double("radius multiplier");
  b.radius = prm.get_double("radius");
  b.stiffness_unit = prm.get("stiffness unit");
  b.normal_stiffness = prm.get_double("normal stiffness");
  b.shear_stiffness = prm.get_double("shear stiffness");
  b.normal_strength = prm.get_double("normal strength");
  b.shear_strength = prm.get_double("shear strength");
  b.moment_factor = prm.get_double("moment contribution factor");
  b.gap_tolerance = prm.get_double("gap tolerance");
  b.fraction = prm.get_double("bonded fraction");
  b.seed = prm.get_integer("seed");
  b.cement.specific_gravity_cement = prm.get_double("cement specific gravity");
  b.cement.specific_gravity_grains = prm.get_double("grain specific gravity");
  if (!b.install)
    return b;
  auto positive = [&](const char* name, double v) {
    if (!(v > 0))
      prm.fail(name, "must be positive");
  };
  positive("normal stiffness", b.normal_stiffness);
  positive("shear stiffness", b.shear_stiffness);
  positive("normal strength", b.normal_strength);
  positive("shear strength", b.shear_strength);
  positive("cement specific gravity", b.cement.specific_gravity_cement);
  positive("grain specific gravity", b.cement.specific_gravity_grains);
  if (!(b.fraction >= 0 && b.fraction <= 1))
    prm.fail("bonded fraction", "must lie in [0, 1]");
  if (b.radius_from == "cement content") {
    positive("cement content", b.cement_content);
    if (!(b.fraction > 0))
      prm.fail("bonded fraction", "must be positive when the bond radius follows from a "
                                  "cement content");
  } else if (b.radius_from == "radius multiplier") {
    if (!(b.radius_multiplier > 0 && b.radius_multiplier <= 1))
      prm.fail("radius multiplier", "must lie in (0, 1]: a bond no wider than the smaller sphere");
  } else {
    positive("radius", b.radius);
  }
  return b;
}

BondInstallationOptions resolve_bond_options(const BondParameters& bp, Simulation& sim) {
  require_packing(sim, "bond installation");
  refresh_pairs(sim);
  SpecimenForBonds s;
  s.d50 = median_diameter_by_mass(sim.particles);
  s.coordination = [&] {
    return 2.0 * static_cast<double>(bond_candidates(sim, bp.gap_tolerance).size()) /
           static_cast<double>(sim.particles.size());
  };
  s.calibrate = [&](double cc) {
    return calibrate_bond_radius(sim, bp.gap_tolerance, cc, bp.cement);
  };
  return resolve_bond_options(bp, s);
}

BondInstallationOptions resolve_bond_options(const BondParameters& bp, const SpecimenForBonds& s) {
  BondInstallationOptions o;
  o.sigma_c = bp.normal_strength;
  o.tau_c = bp.shear_strength;
  o.moment_factor = bp.moment_factor;
  o.gap_tolerance = bp.gap_tolerance;
  o.fraction = bp.fraction;
  o.seed = static_cast<std::uint64_t>(bp.seed);
  const double d50 = s.d50;
  double ref_radius;
  if (bp.radius_from == "cement content") {
    if (!(bp.fraction > 0))
      throw Error("bonds: a cement content needs a positive bonded fraction");
    const double cc_full = bp.cement_content / bp.fraction;
    o.radius_mode = BondInstallationOptions::Radius::absolute;
    if (bp.calibration == "mean field")
      o.radius = bond_radius_for_cement_content(cc_full, d50, s.coordination(), bp.cement);
    else
      o.radius = s.calibrate(cc_full);
    ref_radius = o.radius;
  } else if (bp.radius_from == "radius multiplier") {
    o.radius_mode = BondInstallationOptions::Radius::multiplier;
    o.radius_multiplier = bp.radius_multiplier;
    ref_radius = bp.radius_multiplier * 0.5 * d50;
  } else {
    o.radius_mode = BondInstallationOptions::Radius::absolute;
    o.radius = bp.radius;
    ref_radius = bp.radius;
  }
  if (bp.stiffness_unit == "per area") {
    o.kn = bp.normal_stiffness;
    o.ks = bp.shear_stiffness;
  } else {
    o.kn = stiffness_per_area(bp.normal_stiffness, ref_radius);
    o.ks = stiffness_per_area(bp.shear_stiffness, ref_radius);
  }
  return o;
}

CaseBonds install_case_bonds(Simulation& sim, const BondParameters& bp) {
  CaseBonds b;
  b.options = resolve_bond_options(bp, sim);
  b.report = install_bonds(sim, b.options, bp.cement);
  limit_time_step_to_bonds(sim, b.report.stable_time_step);
  return b;
}

void limit_time_step_to_bonds(Simulation& sim, double stable_time_step) {
  if (sim.time_step() > 0.5 * stable_time_step)
    sim.set_time_step(0.5 * stable_time_step);
}

} // namespace cemdem
