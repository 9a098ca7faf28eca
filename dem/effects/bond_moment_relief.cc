// Bond moment relief: a reading of the reference paper rather than physics
// it leaves out. The study quotes its bonds' strengths (Table 1) without
// saying whether the moments count in full towards the failure stresses, as
// in Potyondy & Cundall (2004) and PFC 4 (cemdem's default), or in part, as
// PFC 5's moment-contribution factor β̄ (pb_mcf) allows. The relief
// δ = 1 − β̄ is the magnitude, so that 0 is the default reading. A
// case-level effect: it switches `Bonds/moment contribution factor`, which
// every bond carries from its installation (parallel_bond.h); parse_effects()
// never lists it.

#include "dem/effects/effect.h"

#include <memory>

namespace cemdem {
namespace {

class BondMomentRelief final : public Effect {
public:
  EffectInfo info() const override {
    return {
        .name = "bond moment relief",
        .summary = "reading: the bonds' moments count (1 - relief)-fold in their failure "
                   "stresses (PFC 5's moment-contribution factor)",
        .reference = "Itasca, PFC 5.0 documentation, Linear Parallel Bond Model (pb_mcf); "
                     "Potyondy & Cundall (2004), Int. J. Rock Mech. Min. Sci. 41:1329, eq. 9",
        .magnitude_path = "Bonds/moment contribution factor",
        .unit = "-",
        .prior_low = 0,
        .prior_high = 1,
        .off = 0,
        .cement_only = true,
    };
  }
  void declare(ParameterSet&) const override {}
  void parse(ParameterSet&) override {}
  double magnitude() const override { return 0; }
  std::vector<std::string> settings(double relief) const override {
    if (relief == 0)
      return {};
    return {"Bonds/moment contribution factor=" + effects::format(1.0 - relief)};
  }
};

} // namespace

std::unique_ptr<Effect> make_bond_moment_relief_effect() {
  return std::make_unique<BondMomentRelief>();
}

} // namespace cemdem
