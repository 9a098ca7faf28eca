#pragma once
// What every kernel over the flat pair list reads and writes: the particles'
// arrays, the pair list's, the Hertz constants per material pair, which
// pairs, and the energy sums per chunk. The Hertz–Mindlin kernel
// (hertz_mindlin_law.cc) and the bonded lanes (bond_lanes.h) add their own
// fields to it.

#include "dem/boundary.h"
#include "dem/hertz_mindlin.h"
#include "dem/material.h"
#include "dem/pair_list.h"
#include "dem/particles.h"

#include <cstdint>
#include <span>
#include <vector>

namespace cemdem {

struct PairKernelArgs {
  const Vec3* x;      // positions [m]
  const Vec3* v;      // velocities [m/s]
  const Vec3* w;      // angular velocities [rad/s]
  const double* rad;  // radii [m]
  const double* mass; // [kg]
  const std::uint16_t* mat;
  const std::uint32_t* pi; // the pair list's i
  const std::uint32_t* pj; // and j
  PairState* st;
  PairOutput* o;
  std::uint8_t* touching;
  const hertz::Constants* cst; // per material pair, nm x nm
  std::size_t nm;
  const std::uint32_t* idx; // the pairs to compute, increasing (nullptr: all, 0 .. np-1)
  std::size_t np;           // how many
  std::size_t nchunks;      // chunks of kPairChunk pairs (of idx)
  double dt;                // [s]
  EnergyTally* partial;     // per chunk
};

// The arguments for `np` pairs (those of `idx`, or the first np when it is
// nullptr). Fills `constants` for every material pair and sets `partial` to
// one zero tally per chunk: both must outlive the kernel's run.
PairKernelArgs pair_kernel_args(const Particles& p, const MaterialTable& materials, PairList& pairs,
                                const std::uint32_t* idx, std::size_t np, double dt,
                                std::span<PairOutput> out, std::vector<hertz::Constants>& constants,
                                std::vector<EnergyTally>& partial);

} // namespace cemdem
