#pragma once
// A history row of a distributed triaxial run without its whole state: every
// rank sums its part (owned grains, the pairs it computes, its boundary
// contacts) exactly (dem/exact_sum.h), one integer reduction adds the parts,
// and the cumulative tallies come to rank 0 in rank order, as an assembly
// sums them. The row has the serial run's bits but for those tallies
// (distributed/assemble.h), for any rank count.
//
// So a record costs a reduction of a few thousand words, not a gather of
// every grain to rank 0 (bench/RESULTS.md, session 26: an assembly costs
// rank 0 about 2 us per grain of the specimen, which at a few dozen ranks
// outweighs the steps between two records). Its checks are the parts' too:
// an instability anywhere stops the run on rank 0 with the state of the
// previous record, gathered then, as the last good one.

#include "triaxial/triaxial_output.h"
#include "triaxial/triaxial_setup.h"

namespace cemdem::distributed {

// Collective. The row of the whole state on rank 0 (`whole`: rank 0's whole
// system, its energy reference and the bonds broken up to its last assembly;
// null elsewhere, where the result is the rank's own share).
HistoryRecord reduced_history_record(const TriaxialSystem& local, const TriaxialSystem* whole);

// Each rank's owned grains at its last good record, and the check that
// makes a state good.
class PartLastGood {
public:
  explicit PartLastGood(const Simulation& local) { keep(local); }

  // Collective. Checks every rank's part (triaxial/run_checkpoint.h's
  // find_instability): true when all are good, and then keeps this one;
  // otherwise false, with `here` this rank's instability, if it has one.
  bool check(const TriaxialSystem& local, std::optional<Instability>& here);
  // Collective, on every rank at the same step of an unstable state (`here`:
  // this rank's instability, if any). Rank 0 puts the parts kept last, in id
  // order, into `out` as the last good state and throws the instability of
  // the lowest grain id; the other ranks wait for it to stop them.
  [[noreturn]] void stop(const std::optional<Instability>& here, TriaxialOutput* out);
  // Collective: rank 0 (`out`; null elsewhere) puts the parts kept last, in
  // id order, into `out` as the last good state.
  void hand_to(TriaxialOutput* out) const;

private:
  void keep(const Simulation& local);

  std::vector<std::byte> kept_; // this rank's owned grains as Migrants
};

} // namespace cemdem::distributed
