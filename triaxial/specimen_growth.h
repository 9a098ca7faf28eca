#pragma once
// The specimen's generation (specimen.h) in its two parts, for a run that
// does something between them: a distributed run decomposes the placed
// grains before the first step of their growth (distributed/triaxial_case.cc).
// generate_specimen is grow_specimen, the energy balance's reference taken,
// and specimen_report.

#include "triaxial/specimen.h"

#include <functional>
#include <vector>

namespace cemdem {

// The grains of the generation as placed, before they grow, in the order of
// their global ids (SpecimenOptions::numbering): positions [m], radii as
// placed [m], radii at full size [m], and the ratio of the two [-].
struct PlacedGrains {
  std::vector<Vec3> x;
  std::vector<double> r, r_full;
  double scale = 1;
};
// Random sequential addition at a solid fraction it reaches easily, of the
// grains a cylinder of the options' size holds at their porosity.
PlacedGrains place_grains(const SpecimenOptions& o);

// The grains placed, grown and relaxed in the held cell, at rest.
// `distribute`, when given, is called once, before the first step, with the
// grains placed, their neighbor list built and their first forces computed:
// a distributed run decomposes there and steps its part. Its argument is
// the largest radius the grains grow to [m].
void grow_specimen(TriaxialRun& run, std::uint16_t grain, const SpecimenOptions& o,
                   const std::function<void(double)>& distribute);

// The generated specimen's numbers, from the whole state. Throws Error when
// its contacts overlap so much that the porosity was out of reach.
SpecimenReport specimen_report(const TriaxialRun& run, const SpecimenOptions& o);

} // namespace cemdem
