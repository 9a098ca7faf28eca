#include "lattice.h"

#include "coupling/swave_probe.h"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>

using namespace cemdem;
using namespace cemdem::test;

namespace {

struct Outcome {
  double v0;
  ProbeAnalysis a;
};

Outcome probe_block(double lambda, double damping, int layers, double threshold, double window) {
  ThreadCount one(1);
  Simulation sim;
  sim.materials.add(table1(0.31, damping, damping));
  sim.materials.add(table1(0.0));
  CubicLattice L;
  L.n = {17, 17, layers};
  const double top = build_lattice_block(sim, L);
  sim.set_time_step(0.2 * sim.stable_time_step());
  sim.initialise();
  const PairMaterial& pm = sim.materials.pair(0, 0);
  const double kt = hertz::shear_stiffness(pm, 0.5 * L.radius, L.overlap);
  const double m = sphere_mass(L.radius, table1().density);
  const double v0 = L.spacing * std::sqrt(kt / (2 * m));
  const double d50 = 2 * L.radius;
  const double height = 11.333 * d50;
  const ProbeGeometry g = select_probe_geometry(sim.particles, std::max(0.0, top - height), top,
                                                0.25 * 17 * d50, 2 * d50, 5, 4);
  const double f = v0 / (lambda * d50);
  PickOptions pick;
  pick.threshold = threshold;
  const ProbeTraces tr = run_probe(sim, g, {f, 1e-4}, 4.5 / f, [&] { sim.step(); });
  return {v0, analyse_probe(tr, g, pick, window / f)};
}

} // namespace

TEST_CASE("explore", "[swave][explore]") {
  for (int layers : {11, 40})
    for (double damping : {0.0, 0.2})
      for (double lambda : {5.0, 9.4}) {
        const Outcome o = probe_block(lambda, damping, layers, 0.1, 1.0);
        std::printf("layers %d damping %.1f lambda %.1f: v0 %.1f sts %.1f (%.3f) cc %.1f (%.3f) "
                    "pairs sts",
                    layers, damping, lambda, o.v0, o.a.vs_sts_ls, o.a.vs_sts_ls / o.v0,
                    o.a.vs_cc_ls, o.a.vs_cc_ls / o.v0);
        for (double v : o.a.vs_sts.velocity)
          std::printf(" %.3f", v / o.v0);
        std::printf(" cc");
        for (double v : o.a.vs_cc.velocity)
          std::printf(" %.3f", v / o.v0);
        std::printf("\n");
        std::fflush(stdout);
      }
}

#include "coupling/swave_static.h"
#include "dem/state_archive.h"

TEST_CASE("explore static", "[swave][explore_static]") {
  ThreadCount one(1);
  for (double damping : {0.0, 0.2}) {
    Simulation sim;
    sim.materials.add(table1(0.31, damping, damping));
    sim.materials.add(table1(0.0));
    CubicLattice L;
    L.n = {17, 17, 11};
    const double top = build_lattice_block(sim, L);
    sim.set_time_step(0.2 * sim.stable_time_step());
    sim.initialise();
    const PairMaterial& pm = sim.materials.pair(0, 0);
    const double kt = hertz::shear_stiffness(pm, 0.5 * L.radius, L.overlap);
    const double m = sphere_mass(L.radius, table1().density);
    const double v0 = L.spacing * std::sqrt(kt / (2 * m));
    MemoryArchive saved;
    sim.save(saved);
    for (double T : {0.02, 0.05, 0.1}) {
      StaticShearSettings s;
      s.strain = 1e-5;
      s.time = T;
      s.grip = 2 * L.spacing;
      s.clearance = L.spacing;
      const StaticShear r = run_static_shear(sim, 0.0, top, 8.5 * L.spacing, s, [&] { sim.step(); },
                                             [&] { sim.load(saved); });
      std::printf("damping %.1f T %.2f: v0 %.2f static vs %.2f (%.4f) gamma %.3g grains %zu G %.4g "
                  "(k_t/2a %.4g) rho %.1f (m/a3 %.1f)\n",
                  damping, T, v0, r.vs, r.vs / v0, r.strain, r.grains, r.modulus,
                  kt / (2 * L.spacing), r.density, m / std::pow(L.spacing, 3));
      std::fflush(stdout);
    }
  }
}
