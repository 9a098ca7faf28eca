#pragma once
// The one list of pair laws and bond laws (registry.cc), chosen by name from
// the parameter file (`Contact/law`, `Bonds/law`), and make_pair_law(), the
// one place a pair law is built: Simulation's default, the particle-file and
// triaxial cases and the benchmark all come here.
//
// Apart from the effects' registry (dem/effects/registry.h) because the two
// lists answer different questions: an effect is a switch with a magnitude,
// a prior and an off value that the gap tool turns on and fits, and any
// number are active at once; a law is a selection, exactly one per role, with
// no magnitude to fit. What joins them is here: make_pair_law() is given the
// active effects and builds the law that runs their hooks, or refuses.
//
// For a case: declare_law_parameters() beside the other sections,
// parse_laws() before anything is built, make_pair_law(laws, bonds, effects)
// where the pair law is made.

#include "dem/laws/law.h"

#include <memory>
#include <string>
#include <string_view>
#include <vector>

namespace cemdem {

// Every registered law, freshly made with its defaults, in registry order
// (the first is the default of its selection).
std::vector<std::unique_ptr<PairLawType>> all_pair_laws();
std::vector<std::unique_ptr<BondLawType>> all_bond_laws();
// One of them by name, or null.
std::unique_ptr<PairLawType> make_pair_law_type(std::string_view name);
std::unique_ptr<BondLawType> make_bond_law_type(std::string_view name);

// The laws of a case as read. Default-constructed: the first of each list
// with its defaults (what a case that names none gets).
class LawChoice {
public:
  LawChoice();
  LawChoice(std::shared_ptr<const PairLawType> pair, std::shared_ptr<const BondLawType> bond,
            std::string source);

  const PairLawType& pair() const { return *pair_; }
  const BondLawType& bond() const { return *bond_; }
  // The parameter file the choice was read from ("" for the defaults).
  const std::string& source() const { return source_; }

private:
  std::shared_ptr<const PairLawType> pair_;
  std::shared_ptr<const BondLawType> bond_;
  std::string source_;
};

// `Contact/law` and each pair law's subsection Contact/<name>; `Bonds/law`
// and the bond laws' own parameters.
void declare_law_parameters(ParameterSet& prm);
// Reads them; an unknown name or a bad value is one Error naming the file
// and the parameter.
LawChoice parse_laws(ParameterSet& prm);

// The pair law of a case. `bonds`: the case installs bonds; `effects`: the
// active effects (null: none). With the default law this is Hertz–Mindlin, or
// Hertz–Mindlin with parallel bonds when the case bonds or a pair effect is
// active (that law runs the effects' hooks, so rolling resistance also acts
// in an uncemented run); the law keeps `effects` for the bond installation.
// `boundaries`: the case has walls, rings or the FE sleeve, which meet the
// grains through the law's boundary form (PairInteraction::boundary_law()).
// A law that cannot carry what the case asks for is one Error naming the
// file and `Contact/law`.
std::unique_ptr<PairInteraction> make_pair_law(const LawChoice& laws, bool bonds,
                                               std::shared_ptr<const ActiveEffects> effects,
                                               bool boundaries = false);
// The same with the default laws (Hertz–Mindlin, parallel bond).
std::unique_ptr<PairInteraction> make_pair_law(bool bonds,
                                               std::shared_ptr<const ActiveEffects> effects);

} // namespace cemdem
