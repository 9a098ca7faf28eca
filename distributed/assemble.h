#pragma once
// Rank 0's view of a distributed run: the whole state in the serial form,
// assembled from every rank's part, from which the history rows, snapshots,
// summary and checkpoints are written by the serial code, unchanged.
//
// Gathering everything to one rank is what makes the output files and
// checkpoints those of a serial run (a checkpoint restarts on any rank
// count); it costs rank 0 the whole state's memory and one gather per
// snapshot, stage end, probe and checkpoint (a history row is a reduction:
// distributed/history_record.h), and stops paying where those gathers near
// the time of the steps between them (bench/RESULTS.md, session 26). The
// other ranks send their parts in chunks of about 1 MiB, made one at a
// time, so that sending costs them no copy of their whole part. Parallel
// HDF5 is the next step.

#include "dem/simulation.h"
#include "distributed/exchange.h"

namespace cemdem::distributed {

// Collective. `whole` (rank 0 only; null elsewhere) is set up as every
// rank's simulation was; it receives the particles (in id order), pairs and
// their outputs, bonds and failure events, wall contacts and reactions,
// tallies (summed in rank order) and clock.
void assemble(Simulation& local, Simulation* whole);

} // namespace cemdem::distributed
