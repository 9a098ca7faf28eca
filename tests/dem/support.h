#pragma once
// Helpers shared by the DEM core tests: the Table 1 material, closed-form
// effective properties computed here (not through the code under test), and a
// small deterministic random generator.

#include "dem/material.h"
#include "dem/particles.h"
#include "dem/vec3.h"

#include <cmath>
#include <cstdint>
#include <numbers>
#include <omp.h>
#include <random>

namespace cemdem::test {

// Table 1 of the reference paper: G = 2.9 GPa, nu = 0.31, rho = 2650 kg/m^3.
inline Material table1(double friction = 0.0, double beta_n = 0.0, double beta_s = 0.0) {
  Material m;
  m.name = "table1";
  m.shear_modulus = 2.9e9;
  m.poisson_ratio = 0.31;
  m.density = 2650.0;
  m.friction = friction;
  m.damping_normal = beta_n;
  m.damping_shear = beta_s;
  return m;
}

// Hertz: 1/E* = (1-nu_a^2)/E_a + (1-nu_b^2)/E_b with E = 2G(1+nu) (Johnson 1985, eq. 4.22).
inline double e_star(const Material& a, const Material& b) {
  const double ea = 2 * a.shear_modulus * (1 + a.poisson_ratio);
  const double eb = 2 * b.shear_modulus * (1 + b.poisson_ratio);
  return 1.0 / ((1 - a.poisson_ratio * a.poisson_ratio) / ea +
                (1 - b.poisson_ratio * b.poisson_ratio) / eb);
}
// Mindlin: 1/G* = (2-nu_a)/G_a + (2-nu_b)/G_b (Johnson 1985, eq. 7.27 with 8 G* a).
inline double g_star(const Material& a, const Material& b) {
  return 1.0 / ((2 - a.poisson_ratio) / a.shear_modulus + (2 - b.poisson_ratio) / b.shear_modulus);
}

inline double sphere_mass(double r, double rho) {
  return rho * 4.0 / 3.0 * std::numbers::pi * r * r * r;
}

// Sets the OpenMP thread count for a scope. Tests of one or two particles run
// on one thread: there the cost of a parallel region exceeds the work, and more
// so on a loaded machine.
class ThreadCount {
public:
  explicit ThreadCount(int n) : old_(omp_get_max_threads()) { omp_set_num_threads(n); }
  ~ThreadCount() { omp_set_num_threads(old_); }
  ThreadCount(const ThreadCount&) = delete;
  ThreadCount& operator=(const ThreadCount&) = delete;

private:
  int old_;
};

inline double rel_err(double got, double want) {
  return std::abs(got - want) / std::abs(want);
}

// Equal to the last bit, component by component.
inline bool same(const Vec3& a, const Vec3& b) {
  return a.x == b.x && a.y == b.y && a.z == b.z;
}

// Deterministic generator: the same numbers on every machine for a given seed.
class Rng {
public:
  explicit Rng(std::uint64_t seed) : g_(seed) {}
  double uniform(double a, double b) {
    // Not std::uniform_real_distribution: its output is implementation-defined.
    const double u = static_cast<double>(g_() >> 11) * 0x1.0p-53;
    return a + (b - a) * u;
  }
  Vec3 in_box(const Vec3& lo, const Vec3& hi) {
    return {uniform(lo.x, hi.x), uniform(lo.y, hi.y), uniform(lo.z, hi.z)};
  }
  Vec3 in_cube(double h) { return in_box({-h, -h, -h}, {h, h, h}); }

private:
  std::mt19937_64 g_;
};

} // namespace cemdem::test
