#pragma once
// Scenario "triaxial": generate a cylindrical specimen in the cell,
// consolidate, (cement,) shear, and record the specimen's response.
//
// Output in DIR: history.csv (every column named in the header),
// summary.json (peak and residual strength, dilatancy, E50, bond counts,
// timings), vtk/particles.pvd, and plots/ (PNG, through gnuplot when present).

#include "dem/parameters.h"
#include "dem/run_options.h"

namespace cemdem {

void declare_triaxial_case(ParameterSet& prm);
void run_triaxial_case(ParameterSet& prm, const RunOptions& options);

} // namespace cemdem
