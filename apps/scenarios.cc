#include "apps/scenarios.h"

#include "base/error.h"
#include "dem/bond_installation.h"
#include "dem/effects/registry.h"
#include "dem/laws/registry.h"
#include "triaxial/triaxial_case.h"

#include "dem/material.h"
#include "dem/particle_file_case.h"
#include "dem/plane_wall.h"
#include "dem/progress.h"
#include "dem/simulation.h"
#include "distributed/file_case.h"
#include "distributed/triaxial_case.h"
#include "fem_membrane/membrane_case.h"
#include <filesystem>
#include <stdexcept>

namespace cemdem {

void declare_all_parameters(DealParameterSet& prm) {
  prm.declare_selection("scenario", "particles from file", "particles from file|triaxial|membrane",
                        "What to run: 'particles from file' (spheres from a CSV, optional walls "
                        "and periodic box); 'triaxial' (specimen generation, consolidation, "
                        "cementation and drained shear in the triaxial cell); 'membrane' (the "
                        "finite-element membrane on its own: inflation, pinched cylinder).");
  declare_simulation_parameters(prm);
  declare_material_sections(prm);
  declare_plane_wall_parameters(prm);
  declare_bond_parameters(prm);
  declare_effect_parameters(prm);
  declare_law_parameters(prm);
  declare_particle_file_case(prm);
  declare_triaxial_case(prm);
  membrane::declare_membrane_case_parameters(prm);
}

void run_scenario(DealParameterSet& prm, const RunOptions& options) {
  const std::string scenario = prm.get("scenario");
  if (scenario != "triaxial" && !options.distributed &&
      (!options.restart.empty() || options.stop_after_steps > 0))
    throw Error(
        prm.source() + ": --restart and --stop-after-steps are for the scenario " +
        (scenario == "particles from file"
             ? "'particles from file' under mpirun only (mpirun -np 1 will do)"
             : "'triaxial' and, under mpirun, 'particles from file', not '" + scenario + "'"));
  if (options.distributed && scenario != "particles from file" && scenario != "triaxial")
    throw Error(prm.source() +
                ": under mpirun only the scenarios 'particles from file' and 'triaxial' run "
                "(decomposed over the ranks); run '" +
                scenario + "' without mpirun");
  if (scenario == "particles from file")
    return options.distributed ? distributed::run_particle_file_case(prm, options)
                               : run_particle_file_case(prm, options);
  if (scenario == "triaxial") {
    membrane::MembraneParameters sleeve;
    sleeve.parse(prm);
    return options.distributed ? distributed::run_triaxial_case(prm, options, sleeve)
                               : run_triaxial_case(prm, options, sleeve);
  }
  if (scenario == "membrane") {
    Progress progress("membrane", options.progress);
    membrane::run_membrane_case(
        prm, options.output_dir.string(),
        [&](double fraction, const std::string& detail) { progress.update(fraction, detail); });
    progress.finish();
    return;
  }
  throw Error(prm.source() + ": unknown scenario '" + scenario + "'");
}

} // namespace cemdem
