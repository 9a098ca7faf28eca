#pragma once
// `mpirun -np N cemdem run CASE.prm` for the scenario "particles from file"
// (dem/particle_file_case.h): the same case, files and summary, its
// particles decomposed over the ranks (distributed/decomposition.h).
//
// Every rank reads the particle file, keeps its box before any list is
// built, cements the pairs it computes (distributed/bond_installation.h)
// and computes their first forces: no rank holds the whole list or bond
// store (rank 0 its whole state for output, distributed/assemble.h). A
// restart reads each rank's part of the checkpoint
// (distributed/checkpoint_part.h), rank 0 the whole too.

#include "base/parameters.h"
#include "dem/run_options.h"

namespace cemdem::distributed {

// Collective: every rank calls it with the same parameters. Bad input
// (bond options rank 0 refuses included) stops every rank with the one
// message (printed by rank 0) before anything is written; an error in the
// run stops every rank (MPI_Abort) after the rank that met it printed it.
void run_particle_file_case(ParameterSet& prm, const RunOptions& options);

} // namespace cemdem::distributed
