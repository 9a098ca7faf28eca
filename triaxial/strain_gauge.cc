#include "triaxial/strain_gauge.h"

#include "triaxial/triaxial_cell.h"

namespace cemdem {

void StrainGauge::zero() {
  const CellState s = cell_.state();
  h_ref_ = s.height;
  v_ref_ = s.volume;
}

bool StrainGauge::begin_shear() {
  if (shearing_)
    return false;
  shearing_ = true;
  zero();
  return true;
}

double StrainGauge::axial_strain() const {
  return (h_ref_ - cell_.state().height) / h_ref_;
}

double StrainGauge::volumetric_strain() const {
  return (v_ref_ - cell_.lateral().enclosed_volume()) / v_ref_;
}

void StrainGauge::save(StateArchive& a) const {
  ArchiveScope s(a, "gauge");
  a.put_scalar("reference_height", h_ref_, "m");
  a.put_scalar("reference_volume", v_ref_, "m^3");
  a.put_scalar("shearing", shearing_);
}

void StrainGauge::load(const StateArchive& a) {
  ArchiveScope s(a, a.contains("gauge/reference_height") ? "gauge" : "output");
  h_ref_ = a.get_scalar<double>("reference_height");
  v_ref_ = a.get_scalar<double>("reference_volume");
  shearing_ = a.get_scalar<bool>("shearing");
}

} // namespace cemdem
