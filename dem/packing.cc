#include "dem/packing.h"

#include "dem/error.h"
#include "dem/simulation.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <random>
#include <string>

namespace cemdem {

namespace {

// Uniform deviate on [0, 1) from the top 53 bits: the same on every platform.
double uniform(std::mt19937_64& rng) { return static_cast<double>(rng() >> 11) * 0x1.0p-53; }

double sphere_volume(double d) { return std::numbers::pi / 6.0 * d * d * d; }

// Random sequential addition of spheres of diameters `d` (placed largest
// first) in the periodic cube [0, L)^3 without overlaps.
std::vector<Vec3> random_sequential_addition(const std::vector<double>& d, double L,
                                             std::mt19937_64& rng) {
  const std::size_t n = d.size();
  const double dmax = *std::max_element(d.begin(), d.end());
  const long nc = std::max(1L, static_cast<long>(std::floor(L / dmax)));
  const double inv = static_cast<double>(nc) / L;
  std::vector<std::vector<std::uint32_t>> cell(static_cast<std::size_t>(nc * nc * nc));
  std::vector<Vec3> x(n);
  std::vector<std::size_t> order(n);
  for (std::size_t k = 0; k < n; ++k)
    order[k] = k;
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return d[a] > d[b]; });
  auto wrap_cell = [nc](long c) { return ((c % nc) + nc) % nc; };
  auto image = [L](double v) { return v - L * std::nearbyint(v / L); };
  for (std::size_t k : order) {
    bool placed = false;
    for (int attempt = 0; attempt < 100000 && !placed; ++attempt) {
      const Vec3 p{uniform(rng) * L, uniform(rng) * L, uniform(rng) * L};
      const long cx = std::min(nc - 1, static_cast<long>(p.x * inv));
      const long cy = std::min(nc - 1, static_cast<long>(p.y * inv));
      const long cz = std::min(nc - 1, static_cast<long>(p.z * inv));
      bool free = true;
      for (long a = -1; a <= 1 && free; ++a)
        for (long b = -1; b <= 1 && free; ++b)
          for (long c = -1; c <= 1 && free; ++c) {
            const auto& members =
                cell[static_cast<std::size_t>((wrap_cell(cz + a) * nc + wrap_cell(cy + b)) * nc +
                                              wrap_cell(cx + c))];
            for (std::uint32_t q : members) {
              const Vec3 dd{image(x[q].x - p.x), image(x[q].y - p.y), image(x[q].z - p.z)};
              const double s = 0.5 * (d[q] + d[k]);
              if (norm2(dd) < s * s) {
                free = false;
                break;
              }
            }
          }
      if (free) {
        x[k] = p;
        cell[static_cast<std::size_t>((cz * nc + cy) * nc + cx)].push_back(
            static_cast<std::uint32_t>(k));
        placed = true;
      }
    }
    if (!placed)
      throw Error("packing: random sequential addition failed (solid fraction too high)");
  }
  return x;
}

} // namespace

double packing_diameter(const PackingOptions& o, double u) {
  const double a = 1.0 / (o.d_min * o.d_min), b = 1.0 / (o.d_max * o.d_max);
  return 1.0 / std::sqrt(a - u * (a - b));
}

Packing build_packing(const PackingOptions& o) {
  if (o.particles < 2)
    throw Error("packing: at least 2 particles needed, got " + std::to_string(o.particles));
  if (!(o.d_min > 0 && o.d_max >= o.d_min))
    throw Error("packing: need 0 < d_min <= d_max");
  if (!(o.solid_fraction > 0.3 && o.solid_fraction < 0.7))
    throw Error("packing: solid fraction must be in (0.3, 0.7), got " +
                std::to_string(o.solid_fraction));

  std::mt19937_64 rng(o.seed);
  const std::size_t n = o.particles;
  std::vector<double> d(n);
  double volume = 0;
  for (std::size_t k = 0; k < n; ++k) {
    d[k] = packing_diameter(o, uniform(rng));
    volume += sphere_volume(d[k]);
  }
  const double L = std::cbrt(volume / o.solid_fraction);
  const double dmax = *std::max_element(d.begin(), d.end());
  if (L < 2.0 * (dmax + 0.1 * dmax))
    throw Error("packing: " + std::to_string(n) + " particles are too few for a periodic box");

  // Start at solid fraction 0.3 without overlaps.
  const double phi0 = 0.3;
  const double s0 = std::cbrt(phi0 / o.solid_fraction);
  std::vector<double> d0(n);
  for (std::size_t k = 0; k < n; ++k)
    d0[k] = s0 * d[k];
  const std::vector<Vec3> x0 = random_sequential_addition(d0, L, rng);

  Simulation sim;
  Material m;
  m.name = "packing";
  m.shear_modulus = o.shear_modulus;
  m.poisson_ratio = o.poisson_ratio;
  m.density = o.density;
  m.friction = 0;
  m.damping_normal = m.damping_shear = 0.5;
  const std::uint16_t mat = sim.materials.add(m);
  sim.domain.lo = {0, 0, 0};
  sim.domain.hi = {L, L, L};
  sim.domain.periodic = {true, true, true};
  // Masses and inertias are those of the final spheres throughout.
  for (std::size_t k = 0; k < n; ++k) {
    const std::size_t i = sim.particles.add(k + 1, x0[k], 0.5 * d[k], o.density, mat);
    sim.particles.radius[i] = 0.5 * d0[k];
  }
  double dmin = *std::min_element(d.begin(), d.end());
  const double dmean = [&] {
    double s = 0;
    for (double v : d)
      s += v;
    return s / static_cast<double>(n);
  }();
  (void)dmin;
  sim.neighbor_search().set_skin(0.05 * dmean);
  sim.set_time_step(0.25 * sim.rayleigh_time_step());

  Particles& p = sim.particles;
  auto set_scale = [&](double s) {
    for (std::size_t k = 0; k < p.size(); ++k)
      p.radius[k] = 0.5 * s * d[p.id[k] - 1];
    sim.neighbor_search().build(p, sim.domain, sim.pairs());
  };
  auto drag = [&](double keep) {
    const std::size_t np = p.size();
#pragma omp parallel for schedule(static)
    for (std::size_t k = 0; k < np; ++k) {
      p.v[k] *= keep;
      p.w[k] *= keep;
    }
  };

  // Growth: radius increments every `every` steps, each followed by a list rebuild.
  const int increments = 60, every = 20;
  std::size_t steps = 0;
  for (int g = 1; g <= increments; ++g) {
    const double s = s0 + (1.0 - s0) * static_cast<double>(g) / increments;
    set_scale(s);
    for (int k = 0; k < every; ++k) {
      sim.step();
      drag(0.98);
      ++steps;
    }
    if (o.verbose && g % 10 == 0)
      std::printf("packing: growth %d/%d, contacts/particle %.2f\n", g, increments,
                  2.0 * static_cast<double>(sim.contacts()) / static_cast<double>(n));
  }
  // Relaxation at the final size.
  for (int k = 0; k < 600; ++k) {
    sim.step();
    drag(0.98);
    ++steps;
  }

  Packing pk;
  pk.domain = sim.domain;
  pk.density = o.density;
  pk.x.resize(n);
  pk.radius.resize(n);
  for (std::size_t k = 0; k < n; ++k) {
    pk.x[p.id[k] - 1] = sim.domain.wrap(p.x[k]);
    pk.radius[p.id[k] - 1] = p.radius[k];
  }
  double vs = 0;
  for (double r : pk.radius)
    vs += 4.0 / 3.0 * std::numbers::pi * r * r * r;
  pk.solid_fraction = vs / (L * L * L);
  const std::size_t c = sim.contacts();
  pk.contacts_per_particle = 2.0 * static_cast<double>(c) / static_cast<double>(n);
  double ov = 0;
  const PairList& pl = sim.pairs();
  for (std::size_t q = 0; q < pl.size(); ++q) {
    const Vec3 dd = sim.domain.minimum_image(p.x[pl.j[q]] - p.x[pl.i[q]]);
    const double u = p.radius[pl.i[q]] + p.radius[pl.j[q]] - norm(dd);
    if (u > 0)
      ov += u;
  }
  pk.mean_overlap = c ? ov / static_cast<double>(c) / dmean : 0.0;
  pk.steps = steps;
  return pk;
}

void add_to_particles(const Packing& pk, Particles& p, std::uint16_t material) {
  for (std::size_t k = 0; k < pk.x.size(); ++k)
    p.add(k + 1, pk.x[k], pk.radius[k], pk.density, material);
}

} // namespace cemdem
