#pragma once
// The specimen's strain gauges: its height and enclosed volume in a reference
// state, from which the axial and volumetric strains are measured
// (compression positive). Zeroed on the specimen after generation, then once
// more at the start of the first shear, as a laboratory zeroes its gauges
// before shearing.
//
// The axial strain ends a shear stage, places its probes and ParaView
// snapshots, and is the bonds' loading state: it belongs to the run
// (triaxial/triaxial_run.h), which the output reads.

#include "dem/state_archive.h"

namespace cemdem {

class TriaxialCell;

class StrainGauge {
public:
  explicit StrainGauge(const TriaxialCell& cell) : cell_(cell) {}

  // The cell's current height and volume become the reference.
  void zero();
  // Zeroes the gauges at the first shear of the run; false (nothing changed)
  // at a later one.
  bool begin_shear();
  // Whether a reference has been taken (not while the specimen is generated).
  bool zeroed() const { return h_ref_ > 0; }
  // Whether the first shear has begun.
  bool shearing() const { return shearing_; }

  double axial_strain() const;      // (H_ref - H) / H_ref [-]
  double volumetric_strain() const; // (V_ref - V) / V_ref [-]

  void save(StateArchive& a) const;
  // Also reads the checkpoints written when the gauges were part of the output.
  void load(const StateArchive& a);

private:
  const TriaxialCell& cell_;
  double h_ref_ = 0; // [m]
  double v_ref_ = 0; // [m^3]
  bool shearing_ = false;
};

} // namespace cemdem
