#pragma once
// LAMMPS/LIGGGHTS data files of granular spheres (`atom_style granular`).
//
// The reader takes the header counts (`N atoms`, `N atom types`) and the box
// (`xlo xhi`, `ylo yhi`, `zlo zhi`), the `Atoms` section with lines
// `id type diameter density x y z [ix iy iz]` and an optional `Velocities`
// section (`id vx vy vz wx wy wz`). The box is periodic in all three
// directions; positions are wrapped into it and image flags are ignored.
// Files ending in `.xz` are decompressed on the fly (`xz -dc`).
//
// Any problem (missing file, unknown header keyword or section, bad number,
// wrong count, non-positive diameter or density, duplicate id, a triclinic box,
// two atoms overlapping by more than half the smaller radius (dem/deep_overlap.h),
// an `N atoms` count that a plain file is too short to hold, checked before
// any memory is reserved for it) throws cemdem::Error with one line
// `FILE:LINE: what is wrong`.

#include "dem/domain.h"
#include "dem/particles.h"
#include "dem/vec3.h"

#include <cstdint>
#include <string>
#include <vector>

namespace cemdem {

struct LammpsAtom {
  GlobalId id = 0;
  int type = 1;
  double diameter = 0; // [m]
  double density = 0;  // [kg/m^3]
  Vec3 x;              // [m], inside the box
  Vec3 v;              // [m/s]
  Vec3 w;              // [rad/s]
};

struct LammpsData {
  std::string title; // the first line of the file
  Domain domain;     // periodic in x, y and z
  int atom_types = 1;
  std::vector<LammpsAtom> atoms; // in file order
};

LammpsData read_lammps_data(const std::string& path);

// Appends the atoms to `p` as spheres of material `material` (global id = atom id).
void add_to_particles(const LammpsData& data, Particles& p, std::uint16_t material);

// Writes the particles as an `atom_style granular` data file (atomically:
// written to PATH.tmp, then renamed), densities from mass and radius.
// Positions are wrapped into the box of `domain`.
void write_lammps_data(const std::string& path, const Particles& p, const Domain& domain,
                       const std::string& title = "cemdem packing");

} // namespace cemdem
