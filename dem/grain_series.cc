#include "dem/grain_series.h"

#include <vector>

namespace cemdem {

GrainSeries::GrainSeries(const std::filesystem::path& dir)
    : particles_(dir, "particles"), bonds_(dir, "bonds") {}

void GrainSeries::write_in_pieces(int ranks, PieceWriter write_pieces) {
  pieces_ = ranks;
  write_pieces_ = std::move(write_pieces);
}

void GrainSeries::write(const Simulation& sim, const BondCarrier* law) {
  if (pieces_ > 0) {
    write_pieces(sim, law);
    return;
  }
  if (law) {
    write_bonds_vtu(bonds_.next_file(), sim.particles, sim.domain, *law);
    bonds_.add(sim.time());
  }
  particles_.write_particles(sim.particles, sim.time());
}

void GrainSeries::write_pieces(const Simulation& sim, const BondCarrier* law) {
  const std::filesystem::path particle_dir = particles_.next_piece_dir(),
                              bond_dir = bonds_.next_piece_dir();
  // Pieces that an earlier run left unlisted go first.
  std::filesystem::remove_all(particle_dir);
  std::filesystem::create_directories(particle_dir);
  if (law) {
    std::filesystem::remove_all(bond_dir);
    std::filesystem::create_directories(bond_dir);
  }
  write_pieces_(particle_dir, law ? bond_dir : std::filesystem::path());
  const auto pieces_in = [&](const std::filesystem::path& dir) {
    std::vector<std::filesystem::path> files;
    for (int r = 0; r < pieces_; ++r)
      files.push_back(piece_file(dir, r));
    return files;
  };
  if (law) {
    std::vector<std::filesystem::path> bond_files = pieces_in(bond_dir);
    bond_files.push_back(bond_dir / "broken.vtu");
    write_bonds_vtu(bond_files.back(), sim.particles, sim.domain, *law, BondSelection::broken);
    write_bonds_pvtu(bonds_.next_pvtu(), piece_sources(bonds_.next_pvtu(), bond_files));
    bonds_.add_pieces(sim.time());
  }
  write_particles_pvtu(particles_.next_pvtu(),
                       piece_sources(particles_.next_pvtu(), pieces_in(particle_dir)));
  particles_.add_pieces(sim.time());
}

} // namespace cemdem
