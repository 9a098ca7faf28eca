// Bond strength scatter: the cement of real bonds is not uniform, and a
// bonded-particle model with one strength for every bond is too brittle
// (Potyondy & Cundall (2004), Int. J. Rock Mech. Min. Sci. 41:1329, §2.2,
// draw their bond strengths from a distribution for this reason). Here each
// bond's tensile and shear strength are multiplied, at installation, by one
// Weibull variate X per bond (Weibull (1951), J. Appl. Mech. 18:293) with
// mean 1 and coefficient of variation c:
//   F(x) = 1 - exp(-(x/λ)^m),  E[X] = λ Γ(1+1/m) = 1  =>  λ = 1/Γ(1+1/m),
//   c² = Γ(1+2/m)/Γ(1+1/m)² - 1, solved for the shape m (it falls with m).
// X = λ (-ln U)^(1/m) with U uniform on (0, 1) from std::mt19937_64 (bit for
// bit the same on every platform), seeded from Bonds/seed and a constant of
// this effect, so that the choice of the bonded contacts (the seed's own
// stream) is the same with and without the scatter. The bonds are drawn in
// the order of their global ids: the same bonds get the same strengths for
// any thread count, particle order or number of MPI ranks (each rank's bonds
// take the draws of their places in that order, BondSite::place).

#include "base/parameters.h"
#include "dem/effects/effect.h"
#include "dem/random.h"

#include <cmath>
#include <memory>
#include <stdexcept>

namespace cemdem {
namespace {

// c² + 1 = Γ(1+2/m)/Γ(1+1/m)², through lgamma: direct Γ ratios lose the
// small c of a large m to cancellation.
double cov_of_shape(double m) {
  return std::sqrt(std::expm1(std::lgamma(1 + 2 / m) - 2 * std::lgamma(1 + 1 / m)));
}

// The shape for a CoV, by bisection on log m over [1e-2, 1e8] (CoV from
// ~1e-8 to beyond any prior).
double shape_of_cov(double cov) {
  double lo = std::log(1e-2), hi = std::log(1e8);
  for (int it = 0; it < 200 && hi - lo > 1e-14; ++it) {
    const double mid = 0.5 * (lo + hi);
    (cov_of_shape(std::exp(mid)) > cov ? lo : hi) = mid;
  }
  return std::exp(0.5 * (lo + hi));
}

constexpr std::uint64_t kStream = 0xb5ad4eceda1ce2a9ULL; // this effect's stream

class BondStrengthScatter final : public Effect {
public:
  EffectInfo info() const override {
    return {
        .name = "bond strength scatter",
        .summary = "each bond's tensile and shear strength times one Weibull variate of mean 1 "
                   "and the given CoV",
        .reference = "Weibull (1951), J. Appl. Mech. 18:293; Potyondy & Cundall (2004), Int. J. "
                     "Rock Mech. Min. Sci. 41:1329",
        .magnitude_path = "Effects/bond strength scatter/coefficient of variation",
        .unit = "-",
        .prior_low = 0,
        .prior_high = 0.8,
        .off = 0,
        .cement_only = true,
    };
  }
  void declare(ParameterSet& prm) const override {
    effects::declare_magnitude(prm, info(),
                               "CoV of the bonds' strength factor [-], >= 0 (0: off); the "
                               "factor is Weibull with mean 1, drawn per bond from Bonds/seed; "
                               "at most 5.");
  }
  void parse(ParameterSet& prm) override {
    cov_ = effects::read_magnitude(prm, info());
    if (cov_ > 5)
      prm.fail(effects::magnitude_name(info()), "must be at most 5 (Weibull shape above 0.2)");
  }
  double magnitude() const override { return cov_; }

  void on_bonds_installed(std::span<Bond> bonds, std::span<const BondSite> sites,
                          std::uint64_t seed) const override {
    const double m = shape_of_cov(cov_);
    const double scale = 1.0 / std::tgamma(1.0 + 1.0 / m);
    Rng rng(seed ^ kStream);
    std::uint64_t drawn = 0; // places of the stream drawn so far
    for (std::size_t k = 0; k < bonds.size(); ++k) {
      Bond& b = bonds[k];
      // The draw of the bond's place in the stream: a rank's own bonds of a
      // distributed installation skip those of the other ranks.
      if (sites[k].place < drawn)
        throw std::logic_error("bond strength scatter: the new bonds are not in id order");
      rng.discard(sites[k].place - drawn);
      drawn = sites[k].place + 1;
      // U on (0, 1): never 0 or 1, so the factor is positive and finite.
      const double u = (static_cast<double>(rng() >> 11) + 0.5) * 0x1.0p-53;
      const double x = scale * std::pow(-std::log(u), 1.0 / m);
      b.sigma_c *= x;
      b.tau_c *= x;
    }
  }

private:
  double cov_ = 0;
};

} // namespace

std::unique_ptr<Effect> make_bond_strength_scatter_effect() {
  return std::make_unique<BondStrengthScatter>();
}

} // namespace cemdem
