// The registry's entry of the parallel bond (dem/parallel_bond.h), the one
// bond law and the default of `Bonds/law`. Its parameters are the Bonds
// section itself (dem/bond_installation.h), read where the bonds are
// installed, so the entry declares none; a second bond law would put its own
// in Bonds/<its name> and be built by the pair laws that can carry it.

#include "dem/laws/law.h"

namespace cemdem {

namespace {

class ParallelBondType : public BondLawType {
public:
  LawInfo info() const override {
    return {"parallel bond",
            "Potyondy & Cundall's cement beam of radius lambda min(Ra, Rb): incremental force "
            "and moment with stiffness per unit area [Pa/m], tensile and shear strength [Pa]; "
            "parameters in this section",
            "Potyondy & Cundall (2004), Int. J. Rock Mech. Min. Sci. 41:1329"};
  }
};

} // namespace

std::unique_ptr<BondLawType> make_parallel_bond_law_type() {
  return std::make_unique<ParallelBondType>();
}

} // namespace cemdem
