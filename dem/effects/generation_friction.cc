// Generation friction: a reading of the reference paper rather than physics
// it leaves out. The study does not say how its specimens were made, and how
// grains grown to a porosity arrange depends on the friction while they grow:
// frictionless growth gives the most isotropic, best-connected packing
// (cemdem's default), friction fewer contacts, and more of it a looser packing
// than the target (Salot, Gotteland & Villard 2009, Granular Matter 11:221,
// set the density of their triaxial specimens this way). A case-level effect:
// it switches `Triaxial/Specimen/generation friction`; parse_effects() never
// lists it.

#include "dem/effects/effect.h"

#include <memory>

namespace cemdem {
namespace {

class GenerationFriction final : public Effect {
public:
  EffectInfo info() const override {
    return {
        .name = "generation friction",
        .summary = "reading: the interparticle friction while the specimen's grains grow "
                   "(fewer contacts at the same porosity)",
        .reference = "Salot, Gotteland & Villard (2009), Granular Matter 11:221",
        .magnitude_path = "Triaxial/Specimen/generation friction",
        .unit = "-",
        .prior_low = 0,
        // Growth with more friction jams before the cases' porosity of 0.40:
        // at 0.2 the quick specimen's grains overlap by 1.6 % of their size
        // when they reach it, and the run refuses the specimen.
        .prior_high = 0.1,
        .off = 0,
    };
  }
  void declare(ParameterSet&) const override {}
  void parse(ParameterSet&) override {}
  double magnitude() const override { return 0; }
  std::vector<std::string> settings(double mu) const override {
    if (mu == 0)
      return {};
    return {"Triaxial/Specimen/generation friction=" + effects::format(mu)};
  }
};

} // namespace

std::unique_ptr<Effect> make_generation_friction_effect() {
  return std::make_unique<GenerationFriction>();
}

} // namespace cemdem
