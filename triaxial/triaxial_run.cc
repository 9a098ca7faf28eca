#include "triaxial/triaxial_run.h"

#include "dem/bond_carrier.h"
#include "dem/simulation.h"
#include "triaxial/triaxial_cell.h"

namespace cemdem {

TriaxialRun::TriaxialRun(Simulation& sim, TriaxialCell& cell)
    : sim_(sim), cell_(cell), gauge_(cell) {}

void TriaxialRun::step() {
  if (gauge_.zeroed())
    if (BondCarrier* bonds = sim_.pair_interaction().bond_carrier())
      bonds->set_loading_state(gauge_.axial_strain());
  cell_.before_step();
  sim_.step();
  cell_.after_step();
}

void TriaxialRun::save(StateArchive& a) const {
  cell_.save(a);
  gauge_.save(a);
}

void TriaxialRun::load(const StateArchive& a) {
  cell_.load(a);
  gauge_.load(a);
}

} // namespace cemdem
