#pragma once
// The triaxial system as one thing that steps: the simulation, the cell's
// control laws (servos, press) and the strain gauges, and the bonds' loading
// state. Every step of a triaxial run, the specimen's generation and the
// shear-wave probes included, is TriaxialRun::step().

#include "triaxial/strain_gauge.h"

namespace cemdem {

class Simulation;
class StateArchive;
class TriaxialCell;

class TriaxialRun {
public:
  TriaxialRun(Simulation& sim, TriaxialCell& cell);

  // One step: the bonds' loading state set to the axial strain (once the
  // gauges are zeroed, so that failure events carry it), the boundary speeds
  // from the cell's control, the simulation's step, the lateral boundary
  // following the platens.
  void step();

  Simulation& sim() { return sim_; }
  const Simulation& sim() const { return sim_; }
  TriaxialCell& cell() { return cell_; }
  const TriaxialCell& cell() const { return cell_; }
  StrainGauge& gauge() { return gauge_; }
  const StrainGauge& gauge() const { return gauge_; }
  double axial_strain() const { return gauge_.axial_strain(); }

  // The state a checkpoint holds beside the simulation's: the cell's control
  // and the gauges (Simulation::save holds the boundaries themselves).
  void save(StateArchive& a) const;
  void load(const StateArchive& a);

private:
  Simulation& sim_;
  TriaxialCell& cell_;
  StrainGauge gauge_;
};

} // namespace cemdem
