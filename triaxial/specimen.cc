#include "triaxial/specimen_growth.h"

#include "base/error.h"
#include "base/parameters.h"
#include "dem/random.h"
#include "triaxial/measurements.h"
#include "triaxial/triaxial_run.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <numeric>
#include <sstream>
#include <unordered_map>

namespace cemdem {

std::size_t SpecimenOptions::particle_count() const {
  const double v = std::numbers::pi / 4.0 * diameter() * diameter() * height();
  return static_cast<std::size_t>(std::llround((1.0 - porosity) * v / gsd.mean_volume()));
}

void declare_specimen_parameters(ParameterSet& prm) {
  Subsection s(prm, "Specimen");
  prm.declare_double("D50", 0.205, 1e-9, 1e9,
                     "Median grain diameter D50 [m]; the reference study scaled its sand by "
                     "1000 to 0.205 m.");
  prm.declare_double("diameter over D50", 43.9, 1.0, 1e4, "Specimen diameter D / D50 [-].");
  prm.declare_double("height over D50", 29.3, 1.0, 1e4, "Specimen height H / D50 [-].");
  prm.declare_double("d min", 0.1697, 1e-9, 1e9,
                     "Smallest grain diameter [m]; the GSD is linear by mass on [d min, d max] "
                     "(0.1697-0.2403 m: D50 = 0.205 m, Cu = 1.2).");
  prm.declare_double("d max", 0.2403, 1e-9, 1e9, "Largest grain diameter [m].");
  prm.declare_double("porosity", 0.38, 0.0, 1.0,
                     "Porosity of the specimen after generation, before consolidation [-]; "
                     "random packings of these grains reach about 0.35 (dense) to 0.45 (loose).");
  prm.declare_double("generation friction", 0.0, 0.0, 10.0,
                     "Interparticle friction while the grains are grown into the cell [-] "
                     "(low friction gives a denser, more isotropic fabric).");
  prm.declare_integer("seed", 1, 0, 2147483647, "Seed of the grain sizes and positions [-].");
  prm.declare_integer("growth steps", 4000, 10, 100000000,
                      "Steps over which the grains grow to full size [-].");
  prm.declare_integer("relax steps", 2000, 0, 100000000,
                      "Steps of relaxation at full size before consolidation [-].");
  prm.declare_selection(
      "grain numbering", "by size", "by size|by position",
      "The grains' global ids: 'by size' numbers them largest first, in the order they are "
      "placed; 'by position' along a grid of cells two largest diameters wide (z, then y, then "
      "x), so that grains close in id are close in space. The ids fix the order of the sums "
      "(so the last bits of a run) and, under mpirun, where each grain's data sits in memory: "
      "the ranks keep their grains in id order, and numbering by position keeps a grain's "
      "neighbours near it in memory, which a specimen far larger than the processor cache "
      "needs (bench/RESULTS.md, 'Grain numbering'). A serial run re-sorts its grains along "
      "its grid anyway (Neighbor search/sort interval).");
}

SpecimenOptions parse_specimen_parameters(ParameterSet& prm) {
  Subsection s(prm, "Specimen");
  SpecimenOptions o;
  o.d50 = prm.get_double("D50");
  o.diameter_over_d50 = prm.get_double("diameter over D50");
  o.height_over_d50 = prm.get_double("height over D50");
  o.gsd.d_min = prm.get_double("d min");
  o.gsd.d_max = prm.get_double("d max");
  o.porosity = prm.get_double("porosity");
  o.generation_friction = prm.get_double("generation friction");
  o.seed = static_cast<std::uint64_t>(prm.get_integer("seed"));
  o.growth_steps = static_cast<std::size_t>(prm.get_integer("growth steps"));
  o.relax_steps = static_cast<std::size_t>(prm.get_integer("relax steps"));
  o.numbering = prm.get("grain numbering") == "by position"
                    ? SpecimenOptions::Numbering::by_position
                    : SpecimenOptions::Numbering::by_size;
  if (!(o.gsd.d_max >= o.gsd.d_min))
    prm.fail("d max", "must not be smaller than 'd min'");
  if (o.porosity < 0.30 || o.porosity > 0.50)
    prm.fail("porosity", "random packings of near-uniform spheres reach porosities of about "
                         "0.35 to 0.45; values outside [0.30, 0.50] cannot be generated");
  if (o.diameter() < 4.0 * o.gsd.d_max || o.height() < 4.0 * o.gsd.d_max)
    prm.fail("diameter over D50", "the specimen must be at least 4 largest grains wide and high "
                                  "to hold a packing");
  return o;
}

namespace {

// Random sequential addition in the cylinder with a hash grid.
std::vector<Vec3> place_without_overlap(const std::vector<double>& r, double R, double H,
                                        Rng& rng) {
  const double rmax = *std::max_element(r.begin(), r.end());
  const double cell = 2.0 * rmax;
  auto key = [&](long a, long b, long c) {
    return (a * 73856093L) ^ (b * 19349663L) ^ (c * 83492791L);
  };
  std::unordered_map<long, std::vector<std::uint32_t>> grid;
  std::vector<Vec3> x(r.size());
  for (std::size_t k = 0; k < r.size(); ++k) {
    bool placed = false;
    for (int attempt = 0; attempt < 20000 && !placed; ++attempt) {
      const double rho = (R - r[k]) * std::sqrt(uniform01(rng));
      const double th = 2.0 * std::numbers::pi * uniform01(rng);
      const Vec3 c{rho * std::cos(th), rho * std::sin(th),
                   r[k] + (H - 2.0 * r[k]) * uniform01(rng)};
      const long ia = static_cast<long>(std::floor(c.x / cell));
      const long ib = static_cast<long>(std::floor(c.y / cell));
      const long ic = static_cast<long>(std::floor(c.z / cell));
      bool free = true;
      for (long a = ia - 1; a <= ia + 1 && free; ++a)
        for (long b = ib - 1; b <= ib + 1 && free; ++b)
          for (long e = ic - 1; e <= ic + 1 && free; ++e) {
            const auto it = grid.find(key(a, b, e));
            if (it == grid.end())
              continue;
            for (std::uint32_t j : it->second)
              if (norm2(x[j] - c) < (r[j] + r[k]) * (r[j] + r[k])) {
                free = false;
                break;
              }
          }
      if (free) {
        x[k] = c;
        grid[key(ia, ib, ic)].push_back(static_cast<std::uint32_t>(k));
        placed = true;
      }
    }
    if (!placed)
      throw Error("specimen: could not place grain " + std::to_string(k) +
                  " without overlap; the cell is too small for the grains");
  }
  return x;
}

// The placement's order of the grains along a grid of cells of `cell` [m]:
// cells by z, then y, then x, grains within a cell in placement order.
std::vector<std::size_t> order_by_position(const std::vector<Vec3>& x, double cell) {
  auto c = [&](double v) { return static_cast<long>(std::floor(v / cell)); };
  std::vector<std::size_t> order(x.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    const std::array<long, 3> ka{c(x[a].z), c(x[a].y), c(x[a].x)};
    const std::array<long, 3> kb{c(x[b].z), c(x[b].y), c(x[b].x)};
    return ka < kb;
  });
  return order;
}

template <typename T>
std::vector<T> permuted(const std::vector<T>& v, const std::vector<std::size_t>& order) {
  std::vector<T> out;
  out.reserve(v.size());
  for (std::size_t k : order)
    out.push_back(v[k]);
  return out;
}

} // namespace

PlacedGrains place_grains(const SpecimenOptions& o) {
  const double R = 0.5 * o.diameter(), H = o.height();
  const std::size_t n = o.particle_count();
  PlacedGrains g;
  Rng rng(o.seed);
  g.r_full.resize(n);
  for (double& r : g.r_full)
    r = 0.5 * o.gsd.diameter(uniform01(rng));
  std::sort(g.r_full.begin(), g.r_full.end(), std::greater<>());

  // Place at a solid fraction random sequential addition reaches easily.
  g.scale = std::min(1.0, std::cbrt(0.22 / (1.0 - o.porosity)));
  g.r.resize(n);
  for (std::size_t k = 0; k < n; ++k)
    g.r[k] = g.scale * g.r_full[k];
  g.x = place_without_overlap(g.r, R, H, rng);
  if (o.numbering == SpecimenOptions::Numbering::by_position && n > 0) {
    const std::vector<std::size_t> order = order_by_position(g.x, 2.0 * 2.0 * g.r_full.front());
    g.x = permuted(g.x, order);
    g.r = permuted(g.r, order);
    g.r_full = permuted(g.r_full, order);
  }
  return g;
}

void grow_specimen(TriaxialRun& run, std::uint16_t grain, const SpecimenOptions& o,
                   const std::function<void(double)>& distribute) {
  Simulation& sim = run.sim();
  TriaxialCell& cell = run.cell();
  const std::size_t n = o.particle_count();
  if (n < 10)
    throw Error("specimen: the cell holds only " + std::to_string(n) + " grains");
  if (!sim.particles.empty())
    throw Error("specimen: the simulation already holds particles");

  const PlacedGrains placed = place_grains(o);
  const std::vector<double>& r_full = placed.r_full;
  const std::vector<double>& r0 = placed.r;
  const std::vector<Vec3>& x = placed.x;
  const double c = placed.scale;

  const Material real = sim.materials[grain];
  Material gen = real;
  gen.friction = o.generation_friction;
  gen.damping_normal = std::max(real.damping_normal, 0.5);
  gen.damping_shear = std::max(real.damping_shear, 0.5);
  sim.materials.set(grain, gen);
  for (std::size_t k = 0; k < n; ++k)
    sim.particles.add(k, x[k], r0[k], real.density * sim.density_scaling(), grain);

  cell.hold();
  // The step of the smallest grains at their smallest; kept while they grow.
  sim.set_time_step(0.2 * sim.stable_time_step());
  const double rmax_full = *std::max_element(r_full.begin(), r_full.end());
  for (std::size_t s = 1; s <= o.growth_steps; ++s) {
    const double f = c + (1.0 - c) * static_cast<double>(s) / static_cast<double>(o.growth_steps);
    Particles& p = sim.particles;
    const double rho = real.density * sim.density_scaling();
    // By global id: a distributed run's ghosts grow as their owners do.
    for (std::size_t k = 0; k < p.size(); ++k) {
      const double r = f * r_full[p.id[k]];
      p.radius[k] = r;
      p.mass[k] = rho * 4.0 / 3.0 * std::numbers::pi * r * r * r;
      p.inertia[k] = 0.4 * p.mass[k] * r * r;
    }
    // The neighbor list counts the growth against its skin like motion.
    sim.neighbor_search().note_growth((1.0 - c) * rmax_full / static_cast<double>(o.growth_steps));
    if (s == 1) {
      // What the first step would do first (the cell is held: its control
      // sets no speed), so that a distributed run decomposes a state with
      // its list and forces, as it decomposes a running one.
      sim.initialise();
      if (distribute)
        distribute(rmax_full);
    }
    run.step();
  }
  for (std::size_t s = 0; s < o.relax_steps; ++s)
    run.step();
  sim.materials.set(grain, real);
  for (Vec3& v : sim.particles.v)
    v = {};
  for (Vec3& w : sim.particles.w)
    w = {};
}

SpecimenReport specimen_report(const TriaxialRun& run, const SpecimenOptions& o) {
  const Simulation& sim = run.sim();
  const ContactStatistics cs = contact_statistics(sim);
  SpecimenReport rep;
  rep.particles = sim.particles.size();
  rep.porosity = 1.0 - solid_volume(sim.particles) / run.cell().lateral().enclosed_volume();
  rep.coordination = cs.coordination;
  rep.floaters = cs.floaters;
  rep.mean_overlap = cs.mean_overlap;
  rep.steps = o.growth_steps + o.relax_steps;
  if (cs.mean_overlap > 0.01) {
    std::ostringstream m;
    m << "specimen: porosity " << o.porosity << " is below what these grains can pack to "
      << "(after generation the contacts overlap by " << 100.0 * cs.mean_overlap
      << " % of the grain size); raise 'Specimen/porosity'";
    throw Error(m.str());
  }
  return rep;
}

SpecimenReport generate_specimen(TriaxialRun& run, std::uint16_t grain, const SpecimenOptions& o) {
  grow_specimen(run, grain, o, {});
  // The balance of the test starts here: growing the grains and stopping them
  // changed their energy by hand, not through any force.
  run.sim().rebase_energy();
  return specimen_report(run, o);
}

} // namespace cemdem
