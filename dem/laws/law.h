#pragma once
// What a registered law is to the registry (dem/laws/registry.h): a name, its
// parameters in its own subsection, and a factory. The law itself is a
// PairInteraction (dem/pair_interaction.h); this is the recipe that builds it.
//
// A pair law type declares and reads subsection Contact/<name>; a bond law
// type declares its own parameters, if any, beside the Bonds section. parse()
// keeps what it read in the object, so a parsed type builds the law the case
// asked for and a freshly made one builds it with the defaults.

#include "dem/pair_interaction.h"

#include <memory>
#include <string>

namespace cemdem {

class ActiveEffects;
class ParameterSet;

struct LawInfo {
  std::string name;      // what `Contact/law` or `Bonds/law` selects
  std::string summary;   // one line for print-parameters and the README
  std::string reference; // where its physics comes from
};

class BondLawType {
public:
  virtual ~BondLawType() = default;
  virtual LawInfo info() const = 0;
  // Parameters of its own, if any (the parallel bond's are the Bonds section).
  virtual void declare(ParameterSet&) const {}
  virtual void parse(ParameterSet&) {}
};

// What a pair law is built for, beyond its own parameters.
struct PairLawRequest {
  bool bonds = false;                    // the case installs bonds
  const BondLawType* bond_law = nullptr; // the case's Bonds/law (never null from the registry)
  std::shared_ptr<const ActiveEffects> effects; // the active effects; null: none
};

class PairLawType {
public:
  virtual ~PairLawType() = default;
  virtual LawInfo info() const = 0;
  // Its parameters, in subsection Contact/<name>; every doc states the unit.
  virtual void declare(ParameterSet&) const {}
  // Reads them; a bad value is prm.fail() on the parameter.
  virtual void parse(ParameterSet&) {}
  // The law. What it cannot carry (bonds, an effect's hooks) is an Error
  // saying why; the registry adds the file and the parameter.
  virtual std::unique_ptr<PairInteraction> make(const PairLawRequest& request) const = 0;
};

} // namespace cemdem
