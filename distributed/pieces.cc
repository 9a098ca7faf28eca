#include "distributed/pieces.h"

#include "base/error.h"
#include "dem/bond_carrier.h"
#include "dem/vtk_output.h"
#include "distributed/communicator.h"

#include <string>

namespace cemdem::distributed {

namespace {

void put_string(Bytes& b, const std::string& s) {
  put_span<char>(b, std::span<const char>(s.data(), s.size()));
}

std::string get_string(Reader& r) {
  const std::vector<char> c = r.get_vector<char>();
  return {c.begin(), c.end()};
}

} // namespace

void write_own_pieces(const Simulation& local, const std::filesystem::path& particle_dir,
                      const std::filesystem::path& bond_dir) {
  Bytes dirs;
  if (rank() == 0) {
    put_string(dirs, particle_dir.string());
    put_string(dirs, bond_dir.string());
  }
  const Bytes got = broadcast(std::move(dirs));
  Reader r(got);
  const std::filesystem::path particles = get_string(r), bonds = get_string(r);

  // A failed write is reported to rank 0, which stops the run as for its
  // own failures: the other ranks' messages are not seen (apps/main.cc).
  std::string failed;
  int error_number = 0;
  try {
    write_particles_vtu(piece_file(particles, rank()), local.particles);
    const BondCarrier* law = local.pair_interaction().bond_carrier();
    if (law && !bonds.empty())
      write_bonds_vtu(piece_file(bonds, rank()), local.particles, local.domain, *law,
                      BondSelection::intact);
  } catch (const WriteError& e) {
    failed = e.what();
    error_number = e.error_number();
  }
  Bytes mine;
  put(mine, error_number);
  put_string(mine, failed);
  const std::vector<Bytes> all = gather(std::move(mine));
  for (std::size_t k = 0; k < all.size(); ++k) {
    Reader s(all[k]);
    const int e = s.get<int>();
    const std::string what = get_string(s);
    if (!what.empty())
      throw WriteError("rank " + std::to_string(k) + ": " + what, e);
  }
}

} // namespace cemdem::distributed
