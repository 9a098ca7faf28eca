#pragma once
// The one list of optional physical effects (registry.cc), how a case reads
// them from its parameter file, and what the laws are given of them.
//
// For the gap tool: effect_metadata() lists every effect (name, magnitude
// path, unit, prior, binary, summary, reference); effect_settings(name, m)
// gives the `--set` overrides that switch one on at magnitude m (empty for
// the off value of a binary effect). For a case: declare_effect_parameters()
// beside the other sections, parse_effects() before anything is built, and
// make_pair_law() (dem/laws/registry.h) wherever a pair law is constructed.

#include "dem/effects/effect.h"
#include "dem/laws/registry.h" // make_pair_law(), which builds the law that runs the hooks
#include "dem/pair_interaction.h"

#include <memory>
#include <string>
#include <string_view>
#include <vector>

namespace cemdem {

// The effects of a case whose magnitude is not off, in registry order, with
// the hooks the laws call. Immutable once parsed: the pair law and the bond
// installation share it.
class ActiveEffects {
public:
  ActiveEffects() = default;
  explicit ActiveEffects(std::vector<std::unique_ptr<Effect>> effects);

  bool empty() const { return effects_.empty(); }
  const std::vector<std::unique_ptr<Effect>>& list() const { return effects_; }
  const Effect* find(std::string_view name) const;

  // The widest pair scope of the effects: none when no pair hook is active.
  PairScope pair_scope() const { return scope_; }
  bool any_pair_effect() const { return scope_ != PairScope::none; }
  // Each claiming effect's contact_friction() in turn.
  double contact_friction(const ContactSite& site, double mu) const;
  // The effect that owns the pairs' MomentHistory, or null.
  const Effect* moment_effect() const { return moment_; }
  // Each effect's on_bonds_installed() in turn.
  void on_bonds_installed(std::span<Bond> bonds, std::span<const BondSite> sites,
                          std::uint64_t seed) const;

private:
  std::vector<std::unique_ptr<Effect>> effects_;
  std::vector<const Effect*> friction_;
  const Effect* moment_ = nullptr;
  PairScope scope_ = PairScope::none;
};

// Every registered effect, freshly made with its defaults (off), in
// registry order.
std::vector<std::unique_ptr<Effect>> all_effects();
// One of them by name, or null.
std::unique_ptr<Effect> make_effect(std::string_view name);

struct EffectMetadata {
  std::string name;
  std::string magnitude_path; // e.g. "Effects/cement friction/friction increase"
  std::string unit;           // "-" for dimensionless
  double prior_low = 0, prior_high = 0;
  double off = 0;
  bool binary = false;
  bool cement_only = false; // inert without cement (EffectInfo::cement_only)
  std::string summary;
  std::string reference;
};
std::vector<EffectMetadata> effect_metadata();
// The overrides that switch effect `name` on at `magnitude`; throws Error for
// an unknown name or a magnitude outside what the effect takes.
std::vector<std::string> effect_settings(std::string_view name, double magnitude);

// Subsection "Effects" with one subsection per effect.
void declare_effect_parameters(ParameterSet& prm);
// Reads them; a bad value is one Error naming the file and the parameter.
ActiveEffects parse_effects(ParameterSet& prm);

} // namespace cemdem
