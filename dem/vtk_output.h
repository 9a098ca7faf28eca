#pragma once
// ParaView output of the particles: one .vtu per snapshot (spheres as points
// with radius, velocity, spin, force and id) and a .pvd collection that lists
// them with their times. Data arrays are base64-encoded binary.
//
// A distributed run writes each snapshot in pieces instead, as ParaView
// reads them in parallel: every rank its own grains into NAME_<n>/rank_<r>.vtu
// (piece_file()), then one NAME_<n>.pvtu that lists the pieces, and the .pvd
// lists the .pvtu. Together the pieces hold what the serial run's .vtu holds.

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
  // For a series written in pieces: the directory of the next snapshot's
  // pieces and its .pvtu, then add_pieces() once the .pvtu is written.
  std::filesystem::path next_piece_dir() const;
  std::filesystem::path next_pvtu() const;
  void add_pieces(double time);
  const std::filesystem::path& pvd() const { return pvd_; }

  // The files listed so far as (time, file name); restore() continues a
  // series after a restart with these: later files, written after the
  // checkpoint, are dropped from the .pvd and deleted, so that the series
  // the restarted run writes is the one an uninterrupted run writes.
  const std::vector<std::pair<double, std::string>>& entries() const { return entries_; }
  void restore(std::vector<std::pair<double, std::string>> entries);

private:
  void write_pvd() const;
  // NAME_<k>: snapshot k's file name without its extension, or its pieces' directory.
  std::string stem(std::size_t k) const;

  std::filesystem::path dir_, pvd_;
  std::string name_;
  std::vector<std::pair<double, std::string>> entries_;
};

// The particles that are not ghosts (Particles::ghost) as one VTK XML
// UnstructuredGrid, written atomically: a serial run's snapshot, or a rank's
// piece of one.
void write_particles_vtu(const std::filesystem::path& path, const Particles& p);
// The .pvtu that lists `pieces` (paths relative to the .pvtu's directory) of
// write_particles_vtu(), written atomically.
void write_particles_pvtu(const std::filesystem::path& path,
                          const std::vector<std::string>& pieces);

// The piece of rank `rank` in the piece directory `dir` of a series.
std::filesystem::path piece_file(const std::filesystem::path& dir, int rank);
// The pieces `files` as the .pvtu `pvtu` names them: relative to its directory.
std::vector<std::string> piece_sources(const std::filesystem::path& pvtu,
                                       const std::vector<std::filesystem::path>& files);

// One data array of a .pvtu's header: VTK type, name, components.
struct PvtuArray {
  const char* type;
  const char* name;
  int components;
};
// A .pvtu listing `pieces` whose point data (or, with `cell_data`, cell data)
// are `arrays`, points Float64, written atomically.
void write_pvtu(const std::filesystem::path& path, const std::vector<PvtuArray>& arrays,
                bool cell_data, const std::vector<std::string>& pieces);

// Appends `bytes` bytes as one VTK binary data block (UInt32 length header,
// then the data), base64-encoded.
void append_vtk_binary(std::string& out, const void* data, std::size_t bytes);

} // namespace cemdem
