#include "dem/packing.h"

#include "dem/error.h"
#include "dem/grain_size.h"
#include "dem/random.h"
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

double sphere_volume(double d) {
  return std::numbers::pi / 6.0 * d * d * d;
}

} // namespace

double packing_diameter(const PackingOptions& o, double u) {
  return LinearMassGsd{o.d_min, o.d_max}.diameter(u);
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
    d[k] = packing_diameter(o, uniform01(rng));
    volume += sphere_volume(d[k]);
  }
  const double L = std::cbrt(volume / o.solid_fraction);
  const double dmax = *std::max_element(d.begin(), d.end());
  if (L < 2.0 * (dmax + 0.1 * dmax))
    throw Error("packing: " + std::to_string(n) + " particles are too few for a periodic box");

  // Start from uniformly random centres with the spheres enlarged to solid
  // fraction 0.66, above jamming: quenching such a state lands near random
  // close packing (O'Hern et al., PRE 68, 011306, 2003), where growing
  // non-overlapping spheres at this rate jams looser (~0.62).
  const double phi0 = 0.66;
  const double s0 = std::cbrt(phi0 / o.solid_fraction);
  std::vector<Vec3> x0(n);
  for (Vec3& v : x0)
    v = {uniform01(rng) * L, uniform01(rng) * L, uniform01(rng) * L};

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
    sim.particles.radius[i] = 0.5 * s0 * d[k];
  }
  const double dmean = [&] {
    double s = 0;
    for (double v : d)
      s += v;
    return s / static_cast<double>(n);
  }();
  sim.neighbor_search().set_skin(0.05 * dmean);
  sim.set_time_step(0.25 * sim.rayleigh_time_step());

  Particles& p = sim.particles;
  auto set_scale = [&](double s) {
    for (std::size_t k = 0; k < p.size(); ++k)
      p.radius[k] = 0.5 * s * d[p.id[k] - 1];
    sim.neighbor_search().build(p, sim.domain, sim.pairs());
  };
  // Velocity drag, and a cap on the displacement per step (a quarter of the skin).
  const double vcap = 0.25 * sim.neighbor_search().skin() / sim.time_step();
  auto drag = [&](double keep) {
    const std::size_t np = p.size();
#pragma omp parallel for schedule(static)
    for (std::size_t k = 0; k < np; ++k) {
      p.v[k] *= keep;
      p.w[k] *= keep;
      const double v2 = norm2(p.v[k]);
      if (v2 > vcap * vcap)
        p.v[k] *= vcap / std::sqrt(v2);
    }
  };

  // Quench: the sizes shrink to the target solid fraction in increments every
  // `every` steps, each followed by a list rebuild; velocities keep 98 % per step.
  const int increments = 30, every = 20;
  const double gdrag = 0.98;
  std::size_t steps = 0;
  for (int g = 1; g <= increments; ++g) {
    const double s = s0 + (1.0 - s0) * static_cast<double>(g) / increments;
    set_scale(s);
    for (int k = 0; k < every; ++k) {
      sim.step();
      drag(gdrag);
      ++steps;
    }
    if (o.verbose && g % 10 == 0)
      std::printf("packing: quench %d/%d, contacts/particle %.2f\n", g, increments,
                  2.0 * static_cast<double>(sim.contacts()) / static_cast<double>(n));
  }
  // Mean overlap of touching pairs relative to the mean diameter.
  auto mean_overlap = [&] {
    const PairList& pl = sim.pairs();
    double ov = 0;
    std::size_t c = 0;
    for (std::size_t q = 0; q < pl.size(); ++q) {
      const Vec3 dd = sim.domain.minimum_image(p.x[pl.j[q]] - p.x[pl.i[q]]);
      const double u = p.radius[pl.i[q]] + p.radius[pl.j[q]] - norm(dd);
      if (u > 0) {
        ov += u;
        ++c;
      }
    }
    return c ? ov / static_cast<double>(c) / dmean : 0.0;
  };
  auto relax = [&](int nsteps) {
    for (int k = 0; k < nsteps; ++k) {
      sim.step();
      drag(gdrag);
      ++steps;
    }
  };
  relax(200);
  // Pressure control: a uniform change of size by a fraction eps changes every
  // overlap by about eps * d, so the sizes follow the overlap error, then relax.
  double scale = 1.0;
  for (int round = 0; round < 8; ++round) {
    const double ov = mean_overlap();
    if (o.verbose)
      std::printf(
          "packing: round %d, solid fraction %.4f, mean overlap/d %.3e, contacts/particle %.2f\n",
          round, o.solid_fraction * scale * scale * scale, ov,
          2.0 * static_cast<double>(sim.contacts()) / static_cast<double>(n));
    if (std::fabs(ov - o.mean_overlap) < 0.1 * o.mean_overlap)
      break;
    const double eps =
        ov == 0 ? o.mean_overlap : std::clamp(0.8 * (o.mean_overlap - ov), -2e-3, 2e-3);
    scale *= 1.0 + eps;
    set_scale(scale);
    relax(150);
  }
  relax(200);
  for (std::size_t k = 0; k < n; ++k) {
    p.v[k] = {};
    p.w[k] = {};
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
  pk.mean_overlap = mean_overlap();
  pk.steps = steps;
  return pk;
}

void add_to_particles(const Packing& pk, Particles& p, std::uint16_t material) {
  for (std::size_t k = 0; k < pk.x.size(); ++k)
    p.add(k + 1, pk.x[k], pk.radius[k], pk.density, material);
}

} // namespace cemdem
