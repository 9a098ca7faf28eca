#pragma once
// `mpirun -np N cemdem run CASE.prm` for the scenario "triaxial", with the
// stacked-wall membrane or the FE sleeve: the case, files, summary and
// checkpoints of a serial run, its grains decomposed over the ranks
// (distributed/decomposition.h).
//
// The specimen's generation runs decomposed: every rank places the grains as
// a serial run does (replicated), then steps its box through their growth
// and relaxation, with either lateral boundary. A bond installation runs on the decomposed
// state (distributed/bond_installation.h). Each rank steps its box; the
// platens' and rings' sums over their contacts are taken over every rank's
// contacts in the serial order (one gather per step for all of them), so
// that every rank's servos move alike and as in the serial run. The FE sleeve is replicated:
// every rank steps the whole sleeve under the nodal forces of every rank's
// contacts, summed in the serial order in that same gather
// (coupling/fe_sleeve.h); its own step is therefore not divided over the
// ranks (bench/RESULTS.md, issue 26: the rank count where that tells). Rank
// 0 assembles the whole state for every history row, snapshot, checkpoint
// and the summary, and decides the checkpoints (and signals) for all ranks;
// the ParaView snapshots are written in pieces, each rank its own grains and
// bonds (distributed/pieces.h).
//
// The optional effects run as in a serial run: the installation's effects
// on each rank's own bonds (each with its place among all new bonds), the
// pair records going with their pairs. The shear-wave probes run on each
// rank's part, with restore points of it and of rank 0's whole state
// (distributed/probe_system.h).

#include "base/parameters.h"
#include "dem/run_options.h"
#include "fem_membrane/membrane.h"

namespace cemdem::distributed {

// Collective: every rank calls it with the same parameters.
void run_triaxial_case(ParameterSet& prm, const RunOptions& options,
                       const membrane::MembraneParameters& sleeve);

} // namespace cemdem::distributed
