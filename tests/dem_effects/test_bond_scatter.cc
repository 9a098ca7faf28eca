// Bond strength scatter: one Weibull factor per bond, mean 1 and the chosen
// CoV, on 10^5 draws against the closed-form moments and CDF; the same seed
// gives the same strengths, whatever the thread count.

#include "../dem/packing.h"
#include "effects_support.h"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <tuple>

using namespace cemdem;
using namespace cemdem::test;

namespace {

// The Weibull shape with CoV c, solved here by its own bisection:
// c² = Γ(1+2/m)/Γ(1+1/m)² - 1.
double shape(double cov) {
  double lo = 0.5, hi = 100;
  for (int k = 0; k < 200; ++k) {
    const double m = 0.5 * (lo + hi);
    const double c = std::sqrt(std::tgamma(1 + 2 / m) / std::pow(std::tgamma(1 + 1 / m), 2) - 1);
    (c > cov ? lo : hi) = m;
  }
  return 0.5 * (lo + hi);
}

// Bonds of unit strength at the places `places` among an installation's
// new bonds (by default 0, 1, ..., n - 1: all of them) through the effect's
// installation hook.
std::vector<double> factors(double cov, std::size_t n, std::uint64_t seed,
                            std::vector<std::uint64_t> places = {}) {
  if (places.empty())
    for (std::size_t k = 0; k < n; ++k)
      places.push_back(k);
  n = places.size();
  const auto fx = effects_from(switch_on("bond strength scatter", cov));
  std::vector<Bond> bonds(n);
  for (Bond& b : bonds)
    b.sigma_c = b.tau_c = 1;
  const PairMaterial m;
  std::vector<BondSite> sites;
  for (std::uint64_t place : places)
    sites.push_back({&m, 0.1, 0.1, place});
  fx->on_bonds_installed(bonds, sites, seed);
  std::vector<double> x(n);
  for (std::size_t k = 0; k < n; ++k) {
    REQUIRE(bonds[k].tau_c == bonds[k].sigma_c); // one factor for both strengths
    x[k] = bonds[k].sigma_c;
  }
  return x;
}

} // namespace

TEST_CASE("Bond strength factors are Weibull with mean 1 and the chosen CoV",
          "[effects][scatter]") {
  for (double cov : {0.1, 0.3, 0.8}) {
    const std::size_t n = 100000;
    std::vector<double> x = factors(cov, n, 12345);
    double mean = 0;
    for (double v : x)
      mean += v;
    mean /= static_cast<double>(n);
    double var = 0;
    for (double v : x)
      var += (v - mean) * (v - mean);
    var /= static_cast<double>(n - 1);
    const double sample_cov = std::sqrt(var) / mean;
    // Mean within 3 standard errors of 1 (the error of the mean is c/sqrt(n)).
    INFO("CoV " << cov << ": mean " << mean << ", CoV " << sample_cov);
    CHECK(std::abs(mean - 1) < 3 * cov / std::sqrt(static_cast<double>(n)));
    CHECK(std::abs(sample_cov - cov) < 0.02 * cov);
    // Kolmogorov–Smirnov against F(x) = 1 - exp(-(x/λ)^m), λ = 1/Γ(1+1/m):
    // below the 1 % critical value 1.628/sqrt(n).
    const double m = shape(cov), lambda = 1 / std::tgamma(1 + 1 / m);
    std::sort(x.begin(), x.end());
    double d = 0;
    for (std::size_t k = 0; k < n; ++k) {
      const double f = 1 - std::exp(-std::pow(x[k] / lambda, m));
      d = std::max({d, std::abs(f - static_cast<double>(k) / n),
                    std::abs(f - static_cast<double>(k + 1) / n)});
    }
    INFO("KS D = " << d << ", shape " << m);
    CHECK(d < 1.628 / std::sqrt(static_cast<double>(n)));
    CHECK(x.front() > 0);
  }
}

TEST_CASE("The same seed gives the same bond strengths, for any thread count",
          "[effects][scatter]") {
  CHECK(factors(0.3, 1000, 7) == factors(0.3, 1000, 7));
  CHECK(factors(0.3, 1000, 7) != factors(0.3, 1000, 8));
  // Installed on a packing: per bond (by its ids) the same strengths on one
  // and on two threads, and the same bonds chosen as without the scatter.
  const auto install = [](int threads, bool scatter) {
    ThreadCount tc(threads);
    Simulation sim;
    const auto mat = sim.materials.add(table1(0.3));
    std::vector<std::string> fx;
    if (scatter)
      fx = switch_on("bond strength scatter", 0.5);
    sim.set_pair_interaction(make_pair_law(true, effects_from(fx)));
    Rng rng(3);
    LatticeSpec spec;
    spec.nx = spec.ny = spec.nz = 8;
    spec.spacing = 1.97 * spec.r0;
    spec.polydispersity = 0.02;
    add_lattice(sim, mat, spec, rng);
    sim.neighbor_search().set_skin(0.1 * spec.r0);
    BondInstallationOptions o;
    o.radius_mode = BondInstallationOptions::Radius::multiplier;
    o.kn = 5e8;
    o.ks = 1e9;
    o.fraction = 0.5;
    o.seed = 99;
    install_bonds(sim, o);
    std::vector<std::tuple<GlobalId, GlobalId, double, double>> out;
    for (const Bond& b : dynamic_cast<const BondedHertzMindlinLaw&>(sim.pair_interaction()).bonds())
      out.emplace_back(b.gid_a, b.gid_b, b.sigma_c, b.tau_c);
    std::sort(out.begin(), out.end());
    return out;
  };
  const auto one = install(1, true), two = install(2, true), plain = install(1, false);
  REQUIRE(one.size() > 100);
  CHECK(one == two);
  REQUIRE(plain.size() == one.size());
  std::size_t changed = 0;
  for (std::size_t k = 0; k < one.size(); ++k) {
    CHECK(std::get<0>(one[k]) == std::get<0>(plain[k]));
    CHECK(std::get<1>(one[k]) == std::get<1>(plain[k]));
    changed += std::get<2>(one[k]) != std::get<2>(plain[k]);
  }
  CHECK(changed == one.size());
}

TEST_CASE("A part of the new bonds gets the strengths the whole installation gives it",
          "[effects][scatter]") {
  // A distributed run's rank installs its own bonds, known by their places
  // among all new bonds in id order (BondSite::place).
  const std::vector<double> all = factors(0.4, 1000, 11);
  std::vector<std::uint64_t> part;
  for (std::uint64_t k = 3; k < 1000; k += 7)
    part.push_back(k);
  const std::vector<double> mine = factors(0.4, 0, 11, part);
  REQUIRE(mine.size() == part.size());
  for (std::size_t k = 0; k < part.size(); ++k)
    CHECK(mine[k] == all[part[k]]);
  // Places out of id order are a caller's error, not other draws.
  CHECK_THROWS_AS(factors(0.4, 0, 11, {5, 2}), std::logic_error);
}
