#pragma once
// The vectorised kernel of BondedHertzMindlinLaw over its bonded pairs (the
// law's interface to dem/bonded_law_lanes.inc; see bonded_law.h).
//
// Each lane does the IEEE operations of the scalar kernel
// (bonded_law_kernel.inc: parallel_bond::update(), touching_pair(),
// hertz::force() held in stick under an intact bond) in its order, without
// FMA, so a pair gets the same bits whichever lane, batch, instruction set or
// thread computes it. A change of the bond law goes to parallel_bond.h and to
// bonded_law_lanes.inc.

#include "dem/boundary.h"
#include "dem/domain.h"
#include "dem/hertz_mindlin.h"
#include "dem/hertz_mindlin_law.h"
#include "dem/pair_kernel_args.h"
#include "dem/pair_list.h"
#include "dem/parallel_bond.h"

#include <cstdint>
#include <vector>

namespace cemdem {

// A bond that failed in the kernel: what its event needs (bonded_law.cc's
// bond_failure_event()). The kernel has set the bond's state and the pair's
// PairState.bond = -1 already.
struct BondFailure {
  std::size_t pair = 0;   // index in the pair list
  std::uint32_t bond = 0; // index in the bond store
  Bond start;             // the bond as it was at the step's start
  Vec3 v_rel;             // the step's contact-point velocity of b relative to a [m/s]
  Vec3 spin_rel;          // ω_b - ω_a [rad/s]
  Vec3 position;          // contact point, not wrapped [m]
  BondStresses stresses;  // the stresses that failed it [Pa]
  BondState mode = BondState::broken_normal;
};

// The pair kernel's arguments over the bonded pairs (idx: their pair indices,
// increasing), and what the bonds need beside them.
struct BondLaneArgs : PairKernelArgs {
  const GlobalId* id;
  Bond* bonds;
  const Domain* domain;
  std::vector<std::vector<BondFailure>>* failures; // per thread, in pair order within one
};

// Runs the kernel of this instruction set (KernelIsa::widest: the CPU's widest)
// over the chunks, on the threads when there are enough of them.
void bond_lane_forces(const BondLaneArgs& args, KernelIsa isa);

} // namespace cemdem
