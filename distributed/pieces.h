#pragma once
// The ParaView snapshot of a distributed run in pieces (dem/grain_series.h):
// each rank writes its own grains, and its intact bonds, itself, so that no
// rank formats the whole specimen and ParaView reads the pieces in parallel.

#include "dem/simulation.h"

#include <filesystem>

namespace cemdem::distributed {

// Collective. Every rank writes piece_file(dir, rank) of its particles into
// rank 0's `particle_dir` and, unless rank 0's `bond_dir` is empty, of its
// intact bonds into `bond_dir` (the directories exist; both arguments are
// read on rank 0 only). Throws WriteError on rank 0 when a rank's write
// failed, naming the rank and the file; the other ranks return.
void write_own_pieces(const Simulation& local, const std::filesystem::path& particle_dir,
                      const std::filesystem::path& bond_dir);

} // namespace cemdem::distributed
