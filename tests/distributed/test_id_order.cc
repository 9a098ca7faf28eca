// A serial state sorted along the neighbor grid, brought into id order for a
// distributed run (distributed/id_order.h): the same particles, pair
// histories and last pair outputs, only in another order, and the next step
// gives the same forces up to the summation order. No MPI.
#include "distributed/id_order.h"

#include "dem/state_archive.h"
#include "tests/dem_bonds/shaken_packing.h"

#include <catch2/catch.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <map>
#include <memory>

using namespace cemdem;

namespace {

// The shaken packing of test_checkpoint, re-sorted along the grid at every
// rebuild; `prepare` false: set up only to load a state into.
std::unique_ptr<Simulation> sorted_system(bool prepare) {
  static const Packing pk = [] {
    PackingOptions po;
    po.particles = 300;
    po.seed = 11;
    return build_packing(po);
  }();
  return test::shaken_bonded_packing(prepare ? &pk : nullptr,
                                     {.fraction = 0.5, .bond_seed = 3, .motion_seed = 17});
}

bool same(const Vec3& a, const Vec3& b) {
  return std::memcmp(&a, &b, sizeof(Vec3)) == 0;
}

// Each pair's state and output keyed by its ids, smaller first, turned into
// that orientation (the force on the second particle, the torques in id order).
struct Keyed {
  PairState state;
  PairOutput out;
};
std::map<std::array<GlobalId, 2>, Keyed> by_ids(const Simulation& sim) {
  std::map<std::array<GlobalId, 2>, Keyed> m;
  const PairList& list = sim.pairs();
  const auto out = sim.pair_output();
  for (std::size_t q = 0; q < list.size(); ++q) {
    const GlobalId a = sim.particles.id[list.i[q]], b = sim.particles.id[list.j[q]];
    Keyed k{list.state[q], q < out.size() ? out[q] : PairOutput{}};
    if (a > b) {
      k.state.shear.fs = -k.state.shear.fs;
      k.state.shear.n = -k.state.shear.n;
      k.out = {-k.out.force, k.out.torque_j, k.out.torque_i};
    }
    m[{std::min(a, b), std::max(a, b)}] = k;
  }
  return m;
}

std::map<GlobalId, std::size_t> index_by_id(const Particles& p) {
  std::map<GlobalId, std::size_t> m;
  for (std::size_t k = 0; k < p.size(); ++k)
    m[p.id[k]] = k;
  return m;
}

} // namespace

TEST_CASE("a grid-sorted state put in id order keeps every particle, history and output",
          "[distributed]") {
  auto a = sorted_system(true);
  for (int s = 0; s < 300; ++s)
    a->step();
  REQUIRE_FALSE(std::is_sorted(a->particles.id.begin(), a->particles.id.end()));
  MemoryArchive saved;
  a->save(saved);
  auto b = sorted_system(false);
  b->load(saved);
  distributed::put_in_id_order(*b);

  const Particles &pa = a->particles, &pb = b->particles;
  REQUIRE(pb.size() == pa.size());
  CHECK(std::adjacent_find(pb.id.begin(), pb.id.end(), std::greater_equal<>()) == pb.id.end());
  const auto at = index_by_id(pa);
  for (std::size_t k = 0; k < pb.size(); ++k) {
    const std::size_t j = at.at(pb.id[k]);
    CHECK(same(pb.x[k], pa.x[j]));
    CHECK(same(pb.v[k], pa.v[j]));
    CHECK(same(pb.w[k], pa.w[j]));
    CHECK(same(pb.f[k], pa.f[j]));
    CHECK(same(pb.t[k], pa.t[j]));
  }
  // Every pair with a history or an output is in the new list with both, bit
  // for bit in its orientation; a pair new to the list has neither.
  const auto ka = by_ids(*a), kb = by_ids(*b);
  int touching = 0;
  for (const auto& [ids, k] : ka) {
    const bool has_output = norm2(k.out.force) > 0;
    if (!k.state.carries_history() && !has_output)
      continue;
    ++touching;
    const auto it = kb.find(ids);
    REQUIRE(it != kb.end());
    CHECK(it->second.state.bond == k.state.bond);
    CHECK(same(it->second.state.shear.fs, k.state.shear.fs));
    CHECK(same(it->second.out.force, k.out.force));
    CHECK(same(it->second.out.torque_i, k.out.torque_i));
    CHECK(same(it->second.out.torque_j, k.out.torque_j));
  }
  CHECK(touching > 300); // a packing: several contacts per grain
  for (const auto& [ids, k] : kb)
    if (!ka.contains(ids))
      CHECK(norm2(k.out.force) == 0);
  CHECK(b->neighbor_search().sort_interval() == 0);

  // The next step: the same forces but for the order of the sums.
  a->step();
  b->step();
  double fmax = 0;
  for (const Vec3& f : pa.f)
    fmax = std::max(fmax, std::sqrt(norm2(f)));
  REQUIRE(fmax > 0);
  const auto after = index_by_id(pa);
  for (std::size_t k = 0; k < pb.size(); ++k)
    CHECK(std::sqrt(norm2(pb.f[k] - pa.f[after.at(pb.id[k])])) < 1e-12 * fmax);
}

TEST_CASE("a state in id order is left as it is", "[distributed]") {
  auto a = sorted_system(true);
  a->neighbor_search().set_sort_interval(0);
  for (int s = 0; s < 50; ++s)
    a->step();
  // The initial build sorted the packing along the grid: into id order first.
  distributed::put_in_id_order(*a);
  const std::size_t builds = a->neighbor_builds();
  const auto before = by_ids(*a);
  distributed::put_in_id_order(*a);
  CHECK(a->neighbor_builds() == builds);
  CHECK(by_ids(*a).size() == before.size());
}
