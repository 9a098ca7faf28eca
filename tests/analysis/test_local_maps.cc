// Local porosity and coordination (paper §5): the sphere-sphere intersection
// volume against closed forms and a numerical integral, the porosity of an
// FCC lattice (1 - pi/(3 sqrt 2)) and its coordination number (12).

#include "analysis/local_maps.h"
#include "analysis/sphere_overlap.h"
#include "tests/analysis/lattice.h"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <numbers>

using namespace cemdem;
using namespace cemdem::analysis;

namespace {
constexpr double pi = std::numbers::pi;

double ball(double r) {
  return 4.0 / 3.0 * pi * r * r * r;
}

// Volume of a spherical cap of height h on a sphere of radius r.
double cap(double r, double h) {
  return pi * h * h * (3 * r - h) / 3.0;
}

// Simpson's rule on the cross-section pi rho(z)^2 of the intersection along
// the line of centres (sphere 1 at 0, sphere 2 at d).
double integrated(double r1, double r2, double d) {
  const double lo = std::max(-r1, d - r2), hi = std::min(r1, d + r2);
  if (hi <= lo)
    return 0;
  const int n = 200;
  auto area = [&](double z) {
    const double a = r1 * r1 - z * z, b = r2 * r2 - (z - d) * (z - d);
    return pi * std::max(0.0, std::min(a, b));
  };
  // Simpson is exact on each side of the plane of the intersection circle,
  // where the cross-section is one parabola.
  auto simpson = [&](double a, double b) {
    const double h = (b - a) / n;
    double s = area(a) + area(b);
    for (int k = 1; k < n; ++k)
      s += area(a + k * h) * (k % 2 ? 4 : 2);
    return s * h / 3;
  };
  const double x = std::clamp((d * d + r1 * r1 - r2 * r2) / (2 * d), lo, hi);
  return simpson(lo, x) + simpson(x, hi);
}
} // namespace

TEST_CASE("sphere-sphere intersection volume is the closed-form lens", "[analysis][lens]") {
  // Equal spheres: pi (4R + d)(2R - d)^2 / 12.
  for (double d : {0.1, 0.5, 1.0, 1.7, 1.99}) {
    const double r = 1.0;
    CHECK(sphere_intersection_volume(r, r, d) ==
          Approx(pi * (4 * r + d) * (2 * r - d) * (2 * r - d) / 12.0).epsilon(1e-13));
  }
  // Unequal: the two caps cut off by the plane of the intersection circle.
  for (auto [r1, r2, d] : {std::tuple{1.0, 0.3, 1.1}, {0.8, 0.5, 0.6}, {2.0, 1.5, 3.0}}) {
    const double x = (d * d + r1 * r1 - r2 * r2) / (2 * d); // plane, from centre 1
    const double v = cap(r1, r1 - x) + cap(r2, r2 - (d - x));
    CHECK(sphere_intersection_volume(r1, r2, d) == Approx(v).epsilon(1e-12));
    CHECK(sphere_intersection_volume(r2, r1, d) == Approx(v).epsilon(1e-12));
    CHECK(sphere_intersection_volume(r1, r2, d) == Approx(integrated(r1, r2, d)).epsilon(1e-9));
  }
  // Apart, touching, containing.
  CHECK(sphere_intersection_volume(1.0, 0.5, 1.6) == 0.0);
  CHECK(sphere_intersection_volume(1.0, 0.5, 1.5) == 0.0);
  CHECK(sphere_intersection_volume(1.0, 0.5, 0.4) == Approx(ball(0.5)).epsilon(1e-15));
  CHECK(sphere_intersection_volume(1.0, 0.5, 0.5) == Approx(ball(0.5)).epsilon(1e-12));
  CHECK(sphere_intersection_volume(0.5, 1.0, 0.0) == Approx(ball(0.5)).epsilon(1e-15));
}

TEST_CASE("FCC lattice: porosity 1 - pi/(3 sqrt 2) and coordination 12", "[analysis][local]") {
  const double r = 0.5e-3; // grain radius [m]; D50 = 1 mm
  const test::SnapshotLattice lattice = test::fcc_with_contacts(r, 8);
  const SnapshotParticles& p = lattice.particles;
  const std::vector<int> counts = lattice.counts;
  const double porosity = 1.0 - pi / (3.0 * std::sqrt(2.0));
  // A measurement sphere 16 D50 across (twice the paper's: at 8 D50 the
  // lattice alone makes the porosity vary by up to ~0.7 % with the position
  // of the centre), at a lattice site, in a hole and at an arbitrary point.
  for (const Vec3& c :
       {Vec3{0, 0, 0}, Vec3{0.7e-3, 0.7e-3, 0.7e-3}, Vec3{-0.313e-3, 0.271e-3, 0.457e-3}}) {
    const LocalState s = measure(p, counts, {c, 16 * r});
    INFO("centre " << c.x << ' ' << c.y << ' ' << c.z);
    CHECK(std::abs(s.porosity - porosity) < 0.005 * porosity);
    CHECK(s.coordination == 12.0);
    CHECK(s.grains > 100);
  }
}
