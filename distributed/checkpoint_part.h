#pragma once
// A rank's part of a whole checkpoint, read without reading the whole.
//
// A checkpoint holds the whole state in the serial form (any rank count
// restarts it). A rank reads the particles' positions and radii and the
// pairs' index columns (particles, bond, effect record) whole, cuts the
// space as the run will (the same Decomposition on every rank), and then
// reads, row by row through a view of the file (dem/selected_rows.h), only
// the particles it will own or hold as a ghost (Exchange::near), the pairs
// between them with their outputs, bonds and effect records, renumbered as
// Exchange::keep_near() renumbers them; everything else (clock, tallies,
// boundaries) as the serial load reads it. The serial loaders do the
// reading, so the part is what loading the whole and keeping what is near
// would give.
//
// A rank holds about 28 B per grain and 16 B per pair of the whole while it
// reads (1M grains: ~0.15 GB), not the whole state (~2.4 GB), and the ranks
// read at the same time.

#include "dem/simulation.h"
#include "dem/state_archive.h"
#include "distributed/exchange.h"

#include <memory>

namespace cemdem::distributed {

// Loads into `sim` (set up as the case that wrote `a`) this rank's part of
// the whole state in `a`, in the checkpoint's particle order, without the
// bond failure events the checkpoint had not written (rank 0's whole state,
// loaded whole, writes them). Returns the exchange that cuts the space for
// the decomposition: its kind and rebalance threshold from `st`, its ghost
// layer from the largest radius of the whole. Collective only in that
// every rank calls it; Error on a checkpoint whose indices are out of range.
std::unique_ptr<Exchange> load_part(const StateArchive& a, Simulation& sim,
                                    const SimulationSettings& st);

} // namespace cemdem::distributed
