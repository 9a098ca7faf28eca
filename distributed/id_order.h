#pragma once
// A serial run's state in the particle order a distributed run keeps.
//
// Every rank keeps its particles, owned and ghosts, in increasing id order
// (lookups by id are binary searches, and the serial order of a
// decomposition is the ids'). A serial run re-sorts its particles along the
// neighbor grid every `Neighbor search/sort interval` rebuilds for memory
// locality, so its checkpoint holds them in another order. Before a
// distributed run decomposes such a state, the state is brought into id
// order here, the same way on every rank: the particles re-sorted with a
// neighbor-list rebuild (histories follow by id, as at any serial sort),
// and the last force evaluation's pair outputs carried over to the new
// list by the pairs' ids. The physics is unchanged; the summation order of
// the continuation is that of the id order, so it gives the same bits on any
// number of ranks, not those of the serial run continued serially (which
// goes on sorting along its grid).

#include "dem/simulation.h"

namespace cemdem::distributed {

// Puts `sim`'s particles in increasing id order (no rebuild when they are)
// and keeps them so: no more sorting along the grid (sort interval 0, which
// a loaded checkpoint may have set otherwise).
void put_in_id_order(Simulation& sim);

} // namespace cemdem::distributed
