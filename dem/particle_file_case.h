#pragma once
// Scenario "particles from file": spheres read from a CSV file, optional
// planar walls and a periodic box, run for a given time. Writes
// DIR/history.csv (energies, wall forces, tracked particles), DIR/summary.json
// and DIR/vtk/particles.pvd.

#include "dem/parameters.h"
#include "dem/run_options.h"

namespace cemdem {

void declare_particle_file_case(ParameterSet& prm);
void run_particle_file_case(ParameterSet& prm, const RunOptions& options);

} // namespace cemdem
