#include "apps/scenarios.h"

#include "coupling/triaxial_case.h"
#include "dem/bond_installation.h"
#include "dem/error.h"
#include "dem/material.h"
#include "dem/particle_file_case.h"
#include "dem/plane_wall.h"
#include "dem/simulation.h"

namespace cemdem {

void declare_all_parameters(ParameterSet& prm) {
  prm.declare_selection("scenario", "particles from file", "particles from file|triaxial",
                        "What to run: 'particles from file' (spheres from a CSV, optional walls "
                        "and periodic box); 'triaxial' (specimen generation, consolidation, "
                        "cementation and drained shear in the triaxial cell).");
  declare_simulation_parameters(prm);
  declare_material_sections(prm);
  declare_plane_wall_parameters(prm);
  declare_bond_parameters(prm);
  declare_particle_file_case(prm);
  declare_triaxial_case(prm);
}

void run_scenario(ParameterSet& prm, const RunOptions& options) {
  const std::string scenario = prm.get("scenario");
  if (scenario == "particles from file")
    return run_particle_file_case(prm, options);
  if (scenario == "triaxial")
    return run_triaxial_case(prm, options);
  throw Error(prm.source() + ": unknown scenario '" + scenario + "'");
}

} // namespace cemdem
