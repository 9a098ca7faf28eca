#pragma once
// Generation of the cylindrical specimen inside the triaxial cell.
//
// The number of grains follows from the cylinder's volume, the target
// porosity and the mean grain volume of the GSD. They are placed without
// overlap at a fraction of their size (random sequential addition), then grown
// back to full size inside the frozen cell with dashpots and (temporarily)
// reduced friction, and relaxed: at full size the specimen fills the cell at
// the target porosity. A porosity too low for these grains to reach shows up
// as large overlaps and is refused; so is one too loose to form a packing.

#include "dem/grain_size.h"
#include "triaxial/triaxial_cell.h"

#include <cstdint>

namespace cemdem {

class ParameterSet;
class TriaxialRun;

struct SpecimenOptions {
  double d50 = 0.205;              // [m]
  double diameter_over_d50 = 43.9; // D / D50 [-]
  double height_over_d50 = 29.3;   // H / D50 [-]
  LinearMassGsd gsd;
  double porosity = 0.38;           // target after generation [-]
  double generation_friction = 0.0; // friction while growing [-]
  std::uint64_t seed = 1;
  std::size_t growth_steps = 4000;
  std::size_t relax_steps = 2000;
  // The grains' global ids after placement: by size (largest first, the
  // order of placement) or by position (along a grid of cells of two largest
  // diameters, so that ids close together are grains close together).
  enum class Numbering { by_size, by_position };
  Numbering numbering = Numbering::by_size;

  double diameter() const { return diameter_over_d50 * d50; }
  double height() const { return height_over_d50 * d50; }
  // Grains the cylinder holds at the target porosity.
  std::size_t particle_count() const;
};

struct SpecimenReport {
  std::size_t particles = 0;
  double porosity = 0;      // after relaxation, from the cell volume [-]
  double coordination = 0;  // mean contacts per particle (pairs) [-]
  std::size_t floaters = 0; // particles with fewer than 3 contacts
  double mean_overlap = 0;  // mean overlap / mean diameter of touching pairs [-]
  std::size_t steps = 0;
};

// Subsection "Specimen".
void declare_specimen_parameters(ParameterSet& prm);
SpecimenOptions parse_specimen_parameters(ParameterSet& prm);

// Fills the run's simulation (which must hold the cell) with the grains of
// material `grain`, the cell held still. Throws Error when the geometry holds
// no grain or the porosity is out of reach.
SpecimenReport generate_specimen(TriaxialRun& run, std::uint16_t grain, const SpecimenOptions& o);

} // namespace cemdem
