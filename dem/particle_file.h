#pragma once
// Particles from a CSV file: one sphere per line,
//   x,y,z,radius,vx,vy,vz,wx,wy,wz[,material]
// in SI units (m, m/s, rad/s); material is an index into the case's material
// list (0 when absent). A first line that is not numeric is a header; blank
// lines and lines starting with '#' are skipped.

#include "dem/particles.h"

#include <cstdint>
#include <filesystem>
#include <vector>

namespace cemdem {

struct ParticleRecord {
  Vec3 x, v, w;
  double radius = 0;
  std::uint16_t material = 0;
  std::size_t line = 0; // line in the file, for messages
};

// Reads and checks the file: every number finite, radius > 0 and normal (no
// denormal), every coordinate within 4.5e9 radii of the origin (rounded by
// less than 1e-6 of the radius), material below
// `materials`, and no two spheres overlapping by more than half the smaller
// radius (a duplicated line, or a file that would explode on the first step).
// Throws Error "FILE:LINE: what is wrong" at the first problem.
std::vector<ParticleRecord> read_particle_file(const std::filesystem::path& file,
                                               std::size_t materials);

// Writes particles in the same format (e.g. the last good state of a run).
void write_particle_file(const std::filesystem::path& file, const Particles& p);

} // namespace cemdem
