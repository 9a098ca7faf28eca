#pragma once
// The interacting pairs of particles and the history each one carries.
//
// Pairs are stored once (i < j by local index), grouped by i in CSR form with
// each group sorted by j, plus the transpose (the pairs in which a particle is
// j). The force loop computes every pair once into a flat array; each particle
// then gathers its pairs in this fixed order, so the sums, and hence the whole
// trajectory, do not depend on the number of threads.

#include "dem/hertz_mindlin.h"
#include "dem/particles.h"

#include <cstdint>
#include <vector>

namespace cemdem {

// History of one pair. `bond` indexes the cement bond of the pair (-1: none);
// a bonded pair stays in the list whatever its separation. `effect` indexes
// the pair's record in the pair law's store of optional-effect history
// (dem/effects/; -1: none, always so when no effect is active); it fills the
// padding after `bond`, so the state stays one cache line.
struct PairState {
  ShearHistory shear;
  std::int32_t bond = -1;
  std::int32_t effect = -1;

  bool carries_history() const { return bond >= 0 || effect >= 0 || norm2(shear.fs) > 0; }
};
static_assert(sizeof(PairState) == 64, "PairState is one cache line");

struct PairList {
  std::vector<std::uint32_t> i, j;   // the two particles of each pair
  std::vector<PairState> state;      // history of each pair
  std::vector<std::uint32_t> begin;  // pairs of particle k as i: [begin[k], begin[k+1])
  std::vector<std::uint32_t> tbegin; // pairs of particle k as j: tpair[tbegin[k] .. tbegin[k+1])
  std::vector<std::uint32_t> tpair;
  // 1 if the pair may have touched at the last force evaluation. A pair with 0
  // has a cleared shear history and a zero output, so the force loop skips it
  // unless it touches now: the pairs within the skin but apart (a third of the
  // list in a dense packing) then cost neither their state's nor their
  // output's cache line. Whoever builds or reorders a list sets 1 for pairs
  // whose state it does not know (set_touching_unknown()).
  std::vector<std::uint8_t> touching;

  std::size_t size() const { return i.size(); }
  void set_touching_unknown() { touching.assign(i.size(), 1); }
};

// Per-pair output of the force loop: the force on j (i gets its negative) and
// the torque on each of the two particles.
struct PairOutput {
  Vec3 force;
  Vec3 torque_i;
  Vec3 torque_j;
};

} // namespace cemdem
