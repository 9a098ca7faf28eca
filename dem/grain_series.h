#pragma once
// The ParaView series of a run's grains: DIR/particles.pvd and, for a pair
// law that carries bonds, DIR/bonds.pvd (dem/vtk_output.h,
// dem/bond_carrier.h). A serial run writes one .vtu of each per snapshot; a
// distributed run writes each snapshot in pieces: every rank its own grains
// and intact bonds, and rank 0 the broken bonds of its whole state (a rank's
// store keeps a broken bond only until the next assembly) and the .pvtu
// files that list them.

#include "dem/bond_carrier.h"
#include "dem/simulation.h"
#include "dem/vtk_output.h"

#include <filesystem>
#include <functional>

namespace cemdem {

class GrainSeries {
public:
  explicit GrainSeries(const std::filesystem::path& dir);

  // The series in pieces from now on: write() makes each snapshot's piece
  // directories and calls `write_pieces(particle_dir, bond_dir)`, which has
  // each of the `ranks` ranks write piece_file(dir, rank) of its own grains,
  // and of its intact bonds, there (a collective call: the other ranks make
  // it beside this write()); `bond_dir` is empty when there are no bonds.
  using PieceWriter =
      std::function<void(const std::filesystem::path&, const std::filesystem::path&)>;
  void write_in_pieces(int ranks, PieceWriter write_pieces);

  // A snapshot of the particles of `sim` and, with `law`, of its bonds.
  void write(const Simulation& sim, const BondCarrier* law);

  VtkSeries& particles() { return particles_; }
  VtkSeries& bonds() { return bonds_; }

private:
  void write_pieces(const Simulation& sim, const BondCarrier* law);

  VtkSeries particles_, bonds_;
  int pieces_ = 0; // ranks writing a piece each; 0: one .vtu per snapshot
  PieceWriter write_pieces_;
};

} // namespace cemdem
