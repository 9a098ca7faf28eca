#pragma once
// ParaView output of the particles: one .vtu per snapshot (spheres as points
// with radius, velocity, spin, force and id) and a .pvd collection that lists
// them with their times. Data arrays are base64-encoded binary.

#include "dem/particles.h"

#include <filesystem>
#include <string>
#include <vector>

namespace cemdem {

class VtkSeries {
public:
  // Writes DIR/NAME_<n>.vtu files and DIR/NAME.pvd.
  VtkSeries(std::filesystem::path dir, std::string name);

  void write_particles(const Particles& p, double time);
  // For a series whose files another writer makes: the path of the next file,
  // then add() once it is written.
  std::filesystem::path next_file() const;
  void add(double time);
  const std::filesystem::path& pvd() const { return pvd_; }

  // The files listed so far as (time, file name); restore() continues a
  // series after a restart with these: later files, written after the
  // checkpoint, are dropped from the .pvd and deleted, so that the series
  // the restarted run writes is the one an uninterrupted run writes.
  const std::vector<std::pair<double, std::string>>& entries() const { return entries_; }
  void restore(std::vector<std::pair<double, std::string>> entries);

private:
  void write_pvd() const;

  std::filesystem::path dir_, pvd_;
  std::string name_;
  std::vector<std::pair<double, std::string>> entries_;
};

// Appends `bytes` bytes as one VTK binary data block (UInt32 length header,
// then the data), base64-encoded.
void append_vtk_binary(std::string& out, const void* data, std::size_t bytes);

} // namespace cemdem
