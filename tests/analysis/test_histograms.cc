// Spherical histograms on equal-area bins and the normal-force statistics.

#include "analysis/force_statistics.h"
#include "analysis/spherical_histogram.h"
#include "dem/random.h"

#include <catch2/catch.hpp>

#include <cmath>
#include <numbers>
#include <numeric>

using namespace cemdem;
using namespace cemdem::analysis;

TEST_CASE("uniform directions fill the equal-area bins evenly", "[analysis][histogram]") {
  // Directions uniform on the sphere (Archimedes: z uniform on [-1, 1]).
  Rng rng(11);
  const std::size_t n = 2'000'000;
  std::vector<Vec3> dirs(n);
  std::vector<double> fn(n), fs(n);
  for (std::size_t k = 0; k < n; ++k) {
    const double z = 2 * uniform01(rng) - 1, phi = 2 * std::numbers::pi * uniform01(rng);
    dirs[k] = SphericalBins::direction(z, phi);
    fn[k] = 1 + uniform01(rng);
    fs[k] = 0.5 * fn[k];
  }
  const SphericalHistogram h = spherical_histogram(dirs, fn, fs);
  REQUIRE(h.bins.size() == 200);
  // 20,000 half-contacts per bin on average: a relative sd of 0.7 %.
  const double expect = 1.0 / 200;
  for (std::size_t b = 0; b < h.bins.size(); ++b) {
    CHECK(h.orientation[b] == Approx(expect).epsilon(0.035));
    CHECK(h.normal_force[b] == Approx(expect).epsilon(0.035));
  }
  CHECK(std::accumulate(h.orientation.begin(), h.orientation.end(), 0.0) ==
        Approx(1.0).epsilon(1e-12));
  CHECK(std::accumulate(h.normal_force.begin(), h.normal_force.end(), 0.0) ==
        Approx(1.0).epsilon(1e-12));
  CHECK(std::accumulate(h.shear_force.begin(), h.shear_force.end(), 0.0) ==
        Approx(0.5).epsilon(1e-12));
}

TEST_CASE("contacts along z fill the polar bins only, half each", "[analysis][histogram]") {
  const std::vector<Vec3> n{{0, 0, 1}, {0, 0, 1}};
  const std::vector<double> f{1, 3}, s{0, 0};
  const SphericalHistogram h = spherical_histogram(n, f, s);
  // At a pole every sector is the same point: compare whole polar bands.
  auto band = [&](const std::vector<double>& v, std::size_t b) {
    return std::accumulate(v.begin() + b * h.bins.sectors, v.begin() + (b + 1) * h.bins.sectors,
                           0.0);
  };
  CHECK(band(h.orientation, 0) == 0.5);
  CHECK(band(h.orientation, h.bins.bands - 1) == 0.5);
  CHECK(band(h.normal_force, 0) == 0.5);
  CHECK(band(h.normal_force, h.bins.bands - 1) == 0.5);
  CHECK(std::accumulate(h.orientation.begin(), h.orientation.end(), 0.0) == 1.0);
}

TEST_CASE("normal-force statistics and the fitted normal distribution", "[analysis][force]") {
  const std::vector<double> f{1, 2, 3, 4};
  const ForceStatistics s = force_statistics(f);
  CHECK(s.mean == 2.5);
  CHECK(s.max == 4);
  CHECK(s.std_dev == Approx(std::sqrt(1.25)));
  CHECK(s.cov() == Approx(std::sqrt(1.25) / 2.5));

  // Forces drawn from N(10, 2) (Box-Muller): the histogram follows the fit.
  Rng rng(5);
  std::vector<double> g;
  for (int k = 0; k < 200000; ++k) {
    const double a = uniform01(rng), b = uniform01(rng);
    g.push_back(10 + 2 * std::sqrt(-2 * std::log(1 - a)) * std::cos(2 * std::numbers::pi * b));
  }
  const ForceStatistics t = force_statistics(g);
  CHECK(t.mean == Approx(10).epsilon(0.002));
  CHECK(t.std_dev == Approx(2).epsilon(0.01));
  const ForceHistogram h = force_histogram(g, t, 30);
  REQUIRE(h.count.size() == 30);
  std::size_t total = 0;
  for (std::size_t b = 0; b < h.count.size(); ++b) {
    total += h.count[b];
    if (h.normal_fit[b] > 2000) // 2 % sd or better
      CHECK(static_cast<double>(h.count[b]) == Approx(h.normal_fit[b]).epsilon(0.1));
  }
  CHECK(total == g.size());
}
