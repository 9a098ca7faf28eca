// Slow checks (ctest label slow, not run in CI):
// - the pinched cylinder within 3 % of 1.8248e-5 on the finest mesh, 256 x 128
//   cells on the whole cylinder (an octant of 64 x 32);
// - the cost of one explicit step at the paper-scale mesh (~17k cells) and a
//   4x finer one, on 1 and 2 threads (printed for the note).
#include "pinched.h"

#include <catch2/catch.hpp>
#include <omp.h>

#include <chrono>
#include <cmath>
#include <ctime>
#include <iostream>

using namespace cemdem::membrane;
using namespace cemdem::membrane::testing;

TEST_CASE("pinched cylinder within 3 percent on the finest mesh", "[membrane][bending][slow]") {
  const double r = pinched_cylinder_ratio(256, 128);
  std::cout << "pinched cylinder 256x128: w/w_ref = " << r << std::endl;
  CHECK(std::abs(r - 1) < 0.03);
}

TEST_CASE("cost of one explicit step", "[membrane][bench][slow]") {
  for (const unsigned int around : {184u, 368u}) {
    MembraneParameters p;
    p.radius = 0.025;
    p.height = 0.1;
    p.cells_around = around;
    p.cells_along = around / 2;
    p.bending = true;
    Membrane m(p);
    m.set_pressure(1e3);
    m.prescribe_end_ring(EndRing::bottom, [](double) { return Vec3{0, 0, 0}; });
    m.prescribe_end_ring(EndRing::top, [](double t) { return Vec3{0, 0, -0.01 * t}; });
    // At the stable step (the sleeve alone), and at 1/200 of it: coupled to
    // the grains, the sleeve steps with the DEM step, two orders of magnitude
    // shorter, and its state changes little per step.
    for (const int fraction : {1, 200})
      for (const int threads : {1, 2}) {
        omp_set_num_threads(threads);
        for (int s = 0; s < 10; ++s)
          m.step(m.stable_time_step() / fraction);
        const int n = 200;
        const auto t0 = std::chrono::steady_clock::now();
        const std::clock_t c0 = std::clock();
        for (int s = 0; s < n; ++s)
          m.step(m.stable_time_step() / fraction);
        const double sec =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        // CPU time as well: on a loaded machine the wall time says little.
        const double cpu = static_cast<double>(std::clock() - c0) / CLOCKS_PER_SEC;
        std::cout << "explicit step of 1/" << fraction << " stable, " << m.n_cells() << " cells, "
                  << threads << " thread(s): wall " << 1e3 * sec / n << " ms/step, cpu "
                  << 1e3 * cpu / n << " ms/step (" << 1e9 * cpu / n / m.n_cells() << " ns/cell)"
                  << std::endl;
      }
    CHECK(std::isfinite(m.energies().kinetic));
  }
}
