#include "apps/scenarios.h"

#include "dem/error.h"
#include "dem/material.h"
#include "dem/particle_file_case.h"
#include "dem/plane_wall.h"
#include "dem/simulation.h"

namespace cemdem {

void declare_all_parameters(ParameterSet& prm) {
  prm.declare_selection("scenario", "particles from file", "particles from file",
                        "What to run: 'particles from file' (spheres from a CSV, optional walls "
                        "and periodic box).");
  declare_simulation_parameters(prm);
  declare_material_sections(prm);
  declare_plane_wall_parameters(prm);
  declare_particle_file_case(prm);
}

void run_scenario(ParameterSet& prm, const RunOptions& options) {
  const std::string scenario = prm.get("scenario");
  if (scenario == "particles from file")
    return run_particle_file_case(prm, options);
  throw Error(prm.source() + ": unknown scenario '" + scenario + "'");
}

} // namespace cemdem
