// The plane-stress neo-Hookean law of fem_membrane/material.h along a strain
// path as the explicit shell visits it: many small changes, now and then a
// jump. With its cache (the last root and the series updates of ln det C2
// and e^y) it must give what the law solved afresh gives, to round-off, and
// both must satisfy the plane-stress condition S33 = 0,
//   mu (C33 - 1) + lambda ln J = 0,  ln J = ln(det C2 C33) / 2,
// evaluated here with std::log.
#include "fem_membrane/gauss_points.h"
#include "fem_membrane/material.h"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <random>

using namespace cemdem::membrane;

namespace {

// Latex: E = 1.4 MPa, nu = 0.49.
constexpr double E = 1.4e6, nu = 0.49;
constexpr double mu = E / (2 * (1 + nu)), lambda = E * nu / ((1 + nu) * (1 - 2 * nu));

// One step of a random walk of the strain, of the given size, kept within
// the range a sleeve sees.
void walk(double (&Eg)[3], double size, std::uniform_real_distribution<double>& u,
          std::mt19937& rng) {
  for (double& e : Eg)
    e += size * u(rng);
  Eg[0] = std::clamp(Eg[0], -0.05, 0.2);
  Eg[1] = std::clamp(Eg[1], -0.05, 0.2);
  Eg[2] = std::clamp(Eg[2], -0.05, 0.05);
}

// |S33| / mu of the root C33 at the in-plane strain Eg.
double s33_residual(const double (&Eg)[3], double C33) {
  const double det2 = (1 + 2 * Eg[0]) * (1 + 2 * Eg[1]) - 4 * Eg[2] * Eg[2];
  const double lnJ = 0.5 * std::log(det2 * C33);
  return std::abs(mu * (C33 - 1) + lambda * lnJ) / mu;
}

} // namespace

TEST_CASE("the cached neo-Hookean law follows a strain path as the law solved afresh",
          "[membrane][material]") {
  std::mt19937 rng(23);
  std::uniform_real_distribution<double> u(-1, 1);
  double cache[NeoHookeanCache::size] = {0, 0, 0, 0, 0};
  // A 2 % prestretch, then a random walk of the strain with steps of 1e-9 to
  // 1e-3 (the series' range, material.h) and a jump of up to 1e-2 every 1000
  // evaluations.
  double Eg[3] = {0.0202, 0.0202, 0.0};
  double worst_s = 0, worst_c33 = 0, worst_w = 0, worst_s33 = 0;
  for (int n = 0; n < 200000; ++n) {
    walk(Eg, n % 1000 == 999 ? 1e-2 : std::pow(10.0, -9 + 6 * (0.5 + 0.5 * u(rng))), u, rng);
    const LawResult cached = neo_hookean_plane_stress(Eg, mu, lambda, cache);
    double fresh_cache[NeoHookeanCache::size] = {0, 0, 0, 0, 0};
    const LawResult fresh = neo_hookean_plane_stress(Eg, mu, lambda, fresh_cache);
    const double s_scale = std::max({std::abs(fresh.S[0]), std::abs(fresh.S[1]), mu * 1e-3});
    for (int k = 0; k < 3; ++k)
      worst_s = std::max(worst_s, std::abs(cached.S[k] - fresh.S[k]) / s_scale);
    worst_c33 = std::max(worst_c33, std::abs(cached.C33 - fresh.C33) / fresh.C33);
    worst_w = std::max(worst_w, std::abs(cached.W - fresh.W) / std::max(fresh.W, mu * 1e-6));
    for (const LawResult* r : {&cached, &fresh})
      worst_s33 = std::max(worst_s33, s33_residual(Eg, r->C33));
  }
  INFO("stress " << worst_s << ", C33 " << worst_c33 << ", energy " << worst_w << ", S33/mu "
                 << worst_s33);
  CHECK(worst_s < 1e-13);
  CHECK(worst_c33 < 1e-14);
  CHECK(worst_w < 1e-12);
  CHECK(worst_s33 < 1e-12);
}

// The force kernel evaluates the law at a cell's four Gauss points at once
// (fem_membrane/gauss_points.h); each lane must take the steps the law takes
// at its point alone, to the bit, and with it satisfy S33 = 0. Four strain
// paths that differ in step size and in when they jump, so that the lanes
// need different numbers of Newton steps and leave the series at different
// evaluations.
TEST_CASE("the neo-Hookean law on four points at once is the law at each point alone",
          "[membrane][material]") {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-1, 1);
  double lanes_cache[4 * NeoHookeanCache::size] = {};
  double alone_cache[4][NeoHookeanCache::size] = {};
  double Eg[4][3];
  for (auto& e : Eg)
    e[0] = e[1] = 0.0202, e[2] = 0.0;
  long differences = 0;
  double worst_s33 = 0;
  for (int n = 0; n < 50000; ++n) {
    for (int q = 0; q < 4; ++q) {
      const bool jump = (n + 250 * q) % 1000 == 999;
      walk(Eg[q], jump ? 1e-2 : std::pow(10.0, -9 - q + 4 * (0.5 + 0.5 * u(rng))), u, rng);
    }
    const lanes::v4 e[3] = {{Eg[0][0], Eg[1][0], Eg[2][0], Eg[3][0]},
                            {Eg[0][1], Eg[1][1], Eg[2][1], Eg[3][1]},
                            {Eg[0][2], Eg[1][2], Eg[2][2], Eg[3][2]}};
    const LawLanes<lanes::v4> together = neo_hookean_lanes(e, mu, lambda, lanes_cache);
    for (int q = 0; q < 4; ++q) {
      const LawResult alone = neo_hookean_plane_stress(Eg[q], mu, lambda, alone_cache[q]);
      differences += alone.S[0] != together.S[0][q] || alone.S[1] != together.S[1][q] ||
                     alone.S[2] != together.S[2][q] || alone.W != together.W[q] ||
                     alone.C33 != together.C33[q];
      for (int k = 0; k < NeoHookeanCache::size; ++k)
        differences += alone_cache[q][k] != lanes_cache[4 * k + q]; // field by field
      worst_s33 = std::max(worst_s33, s33_residual(Eg[q], together.C33[q]));
    }
  }
  CHECK(differences == 0);
  CHECK(worst_s33 < 1e-12);
}
