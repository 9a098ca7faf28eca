#include "distributed/id_order.h"

#include <algorithm>
#include <array>
#include <vector>

namespace cemdem::distributed {

namespace {

// A pair's last output keyed by its particles' ids, smaller first, in the
// orientation of that key: the output of a pair (i, j) is the force on j
// and the torques on i and j, so a key taken the other way round negates
// the force and swaps the torques.
struct KeyedOutput {
  std::array<GlobalId, 2> ids;
  PairOutput out;
};

KeyedOutput keyed(GlobalId gi, GlobalId gj, const PairOutput& o) {
  if (gi < gj)
    return {{gi, gj}, o};
  return {{gj, gi}, {-o.force, o.torque_j, o.torque_i}};
}

} // namespace

void put_in_id_order(Simulation& sim) {
  sim.neighbor_search().set_sort_interval(0);
  const Particles& p = sim.particles;
  if (std::is_sorted(p.id.begin(), p.id.end()))
    return;
  std::vector<KeyedOutput> old;
  {
    const PairList& list = sim.pairs();
    const auto out = sim.pair_output();
    for (std::size_t q = 0; q < list.size() && q < out.size(); ++q)
      old.push_back(keyed(p.id[list.i[q]], p.id[list.j[q]], out[q]));
  }
  std::sort(old.begin(), old.end(),
            [](const KeyedOutput& a, const KeyedOutput& b) { return a.ids < b.ids; });

  sim.neighbor_search().sort_by_id_at_next_build();
  sim.neighbor_search().build(sim.particles, sim.domain, sim.pairs());

  // A pair that touched is in the new list too (a list holds every pair
  // within the skin); one new to the list did not touch: no output.
  const PairList& list = sim.pairs();
  std::vector<PairOutput> out(list.size());
  for (std::size_t q = 0; q < list.size(); ++q) {
    const GlobalId gi = p.id[list.i[q]], gj = p.id[list.j[q]];
    const std::array<GlobalId, 2> key{std::min(gi, gj), std::max(gi, gj)};
    const auto it = std::lower_bound(
        old.begin(), old.end(), key,
        [](const KeyedOutput& a, const std::array<GlobalId, 2>& k) { return a.ids < k; });
    if (it != old.end() && it->ids == key)
      out[q] = keyed(gi, gj, it->out).out; // back into the new list's orientation
  }
  sim.set_pair_output(std::move(out));
}

} // namespace cemdem::distributed
