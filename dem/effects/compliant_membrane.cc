// Compliant membrane: the lateral boundary of the triaxial cell as the
// deal.II finite-element sleeve (fem_membrane/, coupled every step) instead
// of the reference paper's stacked rigid rings, which cannot bulge like a
// latex membrane. A case-level, binary effect: it has no contact hook and no
// parameter of its own; it switches `Triaxial/lateral boundary`, so that the
// gap tool selects it by name through the same list as the others. Because
// it lives in the case's own parameter, parse_effects() never lists it.

#include "dem/effects/effect.h"

#include <memory>

namespace cemdem {
namespace {

class CompliantMembrane final : public Effect {
public:
  EffectInfo info() const override {
    return {
        .name = "compliant membrane",
        .summary = "the FE shell sleeve as lateral boundary instead of the stacked rigid rings",
        .reference = "fem_membrane/README.md (laboratory latex membrane; the reference paper's "
                     "rings are the 'off' state)",
        .magnitude_path = "Triaxial/lateral boundary",
        .unit = "-",
        .prior_low = 0,
        .prior_high = 1,
        .off = 0,
        .binary = true,
    };
  }
  void declare(ParameterSet&) const override {}
  void parse(ParameterSet&) override {}
  double magnitude() const override { return 0; }
  std::vector<std::string> settings(double magnitude) const override {
    if (magnitude == 0)
      return {};
    return {"Triaxial/lateral boundary=fe shell"};
  }
};

} // namespace

std::unique_ptr<Effect> make_compliant_membrane_effect() {
  return std::make_unique<CompliantMembrane>();
}

} // namespace cemdem
