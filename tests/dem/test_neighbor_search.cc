// The cell-grid Verlet list against an all-pairs search
// written here, on random polydisperse packings, open and periodic (down to a
// box of ~2 cut-offs), after random motion and after the particles are
// re-sorted; and the history of pairs carried over a rebuild by global ids.

#include "support.h"

#include "base/error.h"
#include "dem/neighbor_search.h"
#include "dem/simulation.h"

#include <catch2/catch.hpp>

#include <algorithm>
#include <map>
#include <set>
#include <utility>
#include <vector>

using namespace cemdem;
using namespace cemdem::test;

namespace {

using PairSet = std::vector<std::pair<GlobalId, GlobalId>>;

// All pairs whose surfaces are closer than `skin`, by the shortest image
// (written independently of the code under test).
PairSet all_pairs(const Particles& p, const Domain& d, double skin) {
  PairSet out;
  for (std::size_t a = 0; a < p.size(); ++a)
    for (std::size_t b = a + 1; b < p.size(); ++b) {
      double r2 = 0;
      for (int k = 0; k < 3; ++k) {
        double dk = p.x[b][k] - p.x[a][k];
        if (d.periodic[k]) {
          const double l = d.hi[k] - d.lo[k];
          dk -= l * std::round(dk / l);
        }
        r2 += dk * dk;
      }
      const double rc = p.radius[a] + p.radius[b] + skin;
      if (r2 < rc * rc)
        out.emplace_back(std::min(p.id[a], p.id[b]), std::max(p.id[a], p.id[b]));
    }
  std::sort(out.begin(), out.end());
  return out;
}

PairSet listed_pairs(const Particles& p, const PairList& l) {
  PairSet out;
  for (std::size_t q = 0; q < l.size(); ++q) {
    const GlobalId a = p.id[l.i[q]], b = p.id[l.j[q]];
    out.emplace_back(std::min(a, b), std::max(a, b));
  }
  std::sort(out.begin(), out.end());
  return out;
}

// The layout promised by pair_list.h: i < j, grouped by i in CSR order with
// each group sorted by j, and the transpose listing the pairs of each j.
void check_layout(const PairList& l, std::size_t n) {
  REQUIRE(l.begin.size() == n + 1);
  REQUIRE(l.tbegin.size() == n + 1);
  REQUIRE(l.begin[n] == l.size());
  REQUIRE(l.j.size() == l.size());
  REQUIRE(l.state.size() == l.size());
  REQUIRE(l.tpair.size() == l.size());
  bool ok = true;
  for (std::size_t k = 0; k < n; ++k)
    for (std::uint32_t q = l.begin[k]; q < l.begin[k + 1]; ++q) {
      ok = ok && l.i[q] == k && l.j[q] > k && l.j[q] < n;
      ok = ok && (q == l.begin[k] || l.j[q - 1] < l.j[q]);
    }
  CHECK(ok);
  std::vector<std::uint32_t> seen(l.size(), 0);
  bool tok = true;
  for (std::size_t k = 0; k < n; ++k)
    for (std::uint32_t s = l.tbegin[k]; s < l.tbegin[k + 1]; ++s) {
      const std::uint32_t q = l.tpair[s];
      tok = tok && q < l.size() && l.j[q] == k && (s == l.tbegin[k] || l.tpair[s - 1] < q);
      if (q < l.size())
        ++seen[q];
    }
  CHECK(tok);
  CHECK(std::all_of(seen.begin(), seen.end(), [](std::uint32_t c) { return c == 1; }));
}

// Random polydisperse spheres in [lo, hi), overlaps allowed; global ids are
// shuffled and sparse so that they differ from the local indices.
Particles random_packing(std::size_t n, const Vec3& lo, const Vec3& hi, double r0, Rng& rng) {
  Particles p;
  for (std::size_t k = 0; k < n; ++k)
    p.add(3 * (n - k) + 11, rng.in_box(lo, hi), r0 * rng.uniform(0.5, 1.5), 2650, 0);
  return p;
}

void move_randomly(Particles& p, double amplitude, Rng& rng) {
  for (Vec3& x : p.x)
    x += rng.in_cube(amplitude);
}

struct Setting {
  const char* name;
  std::array<bool, 3> periodic;
  Vec3 box;
  std::size_t n;
};

} // namespace

TEST_CASE("Neighbor search finds exactly the all-pairs set", "[dem][neighbor]") {
  ThreadCount one_thread(1); // the thread count is test_threads.cc's business
  const double r0 = 0.01, skin = 0.3 * r0;
  const double cutoff = 2 * 1.5 * r0 + skin; // largest possible cut-off
  const Setting settings[] = {
      {"open box", {false, false, false}, {0.3, 0.2, 0.35}, 1500},
      {"open flat layer", {false, false, false}, {0.4, 0.3, 0.0}, 800},
      {"periodic in x and z", {true, false, true}, {0.25, 0.3, 0.25}, 1500},
      {"periodic cube", {true, true, true}, {0.25, 0.25, 0.25}, 1500},
      {"periodic, 2.05 cut-offs wide",
       {true, true, true},
       {2.05 * cutoff, 2.05 * cutoff, 2.05 * cutoff},
       40},
      {"periodic, 2.5 cut-offs wide",
       {true, true, true},
       {2.5 * cutoff, 2.5 * cutoff, 2.5 * cutoff},
       80},
      {"periodic, 2.99 x 3.5 x 2.5 cut-offs",
       {true, true, true},
       {2.99 * cutoff, 3.5 * cutoff, 2.5 * cutoff},
       150},
      {"periodic in y only, 2.5 cut-offs", {false, true, false}, {0.2, 2.5 * cutoff, 0.2}, 400},
  };
  for (const Setting& st : settings)
    for (int sort_every : {0, 1, 3}) {
      INFO(st.name << ", sort every " << sort_every << " builds");
      Rng rng(1234 + st.n);
      Domain d;
      d.lo = {-0.1, 0.2, 0.05};
      d.hi = d.lo + st.box;
      d.periodic = st.periodic;
      Particles p = random_packing(st.n, d.lo, d.hi, r0, rng);
      std::map<GlobalId, double> radius_of;
      for (std::size_t k = 0; k < p.size(); ++k)
        radius_of[p.id[k]] = p.radius[k];

      NeighborSearch ns(skin, sort_every);
      PairList list;
      for (int round = 0; round < 4; ++round) {
        INFO("round " << round);
        const bool sorted = ns.build(p, d, list);
        CHECK(sorted == (sort_every > 0 && round % sort_every == 0));
        check_layout(list, p.size());
        const PairSet want = all_pairs(p, d, skin);
        CHECK(listed_pairs(p, list) == want);
        if (round == 0)
          CHECK(brute_force_pairs(p, d, skin) == want);
        CHECK(!want.empty());
        // Sorting moves whole particles: every id keeps its own radius.
        bool same = p.size() == radius_of.size();
        for (std::size_t k = 0; k < p.size(); ++k)
          same = same && radius_of.at(p.id[k]) == p.radius[k];
        CHECK(same);
        // Positions are wrapped into the periodic box at a build.
        bool inside = true;
        for (const Vec3& x : p.x)
          for (int k = 0; k < 3; ++k)
            if (d.periodic[k])
              inside = inside && x[k] >= d.lo[k] && x[k] < d.hi[k];
        CHECK(inside);
        // Move: small moves keep the list valid, then big ones (crossing the
        // periodic faces) call for a rebuild.
        move_randomly(p, 0.2 * skin, rng); // |move| <= 0.2 sqrt(3) skin < skin/2
        CHECK(!ns.needs_rebuild(p));
        {
          // The Verlet guarantee: every touching pair is listed.
          const PairSet listed = listed_pairs(p, list);
          const PairSet touching = all_pairs(p, d, 0.0);
          CHECK(std::includes(listed.begin(), listed.end(), touching.begin(), touching.end()));
        }
        move_randomly(p, round % 2 ? 3 * r0 : 0.5 * skin, rng);
        CHECK(ns.needs_rebuild(p));
      }
    }
}

TEST_CASE("Neighbor search refuses a periodic box shorter than two cut-offs", "[dem][neighbor]") {
  Rng rng(5);
  const double r0 = 0.01, skin = 0.2 * r0;
  Domain d;
  d.hi = {0.5, 0.5, 0.5};
  d.periodic = {false, true, false};
  Particles p = random_packing(200, d.lo, d.hi, r0, rng);
  double rmax = 0;
  for (double r : p.radius)
    rmax = std::max(rmax, r);
  d.hi.y = 1.99 * (2 * rmax + skin);
  for (Vec3& x : p.x)
    x.y = d.wrap(x).y;
  NeighborSearch ns(skin);
  PairList list;
  CHECK_THROWS_AS(ns.build(p, d, list), Error);
}

TEST_CASE("Pair history survives a rebuild with re-sorting, keyed by global ids",
          "[dem][neighbor][history]") {
  const double r0 = 0.01, skin = 0.4 * r0;
  Rng rng(99);
  Domain d;
  d.hi = {0.25, 0.25, 0.25};
  d.periodic = {true, true, false};
  Particles p = random_packing(2000, d.lo, d.hi, r0, rng);
  // Ids numbered as a serial run numbers them, and sparse, as a rank of a
  // large distributed run holds them: the two ways the search finds a grain
  // by its id.
  const GlobalId stride = GENERATE(GlobalId{1}, GlobalId{1000});
  INFO("ids " << stride << " apart");
  for (GlobalId& g : p.id)
    g = g * stride + (stride - 1);
  NeighborSearch ns(skin, 1); // re-sort at every build
  PairList list;
  ns.build(p, d, list);

  // A history for each listed pair, a function of its two ids, stored in the
  // orientation of the list (force on j): flips sign with the orientation.
  auto tag = [](GlobalId lo, GlobalId hi) {
    return Vec3{1.0 + static_cast<double>(lo), -0.5 * static_cast<double>(hi), 1e-3};
  };
  std::set<std::pair<GlobalId, GlobalId>> with_history, bonded;
  std::size_t q_bond = 0;
  for (std::size_t q = 0; q < list.size(); ++q) {
    const GlobalId a = p.id[list.i[q]], b = p.id[list.j[q]];
    const GlobalId lo = std::min(a, b), hi = std::max(a, b);
    if (q % 3 == 0)
      continue; // some pairs carry none
    const double sign = b == hi ? 1.0 : -1.0;
    list.state[q].shear.fs = sign * tag(lo, hi);
    list.state[q].shear.n = sign * Vec3{0, 0, 1};
    with_history.insert({lo, hi});
    if (q % 97 == 1) {
      list.state[q].bond = static_cast<std::int32_t>(q);
      bonded.insert({lo, hi});
      q_bond = q;
    }
  }
  REQUIRE(bonded.size() > 5);
  // The bonded pair q_bond: pull its particle j far away (beyond any cut-off,
  // but not across a periodic face); its pair must stay listed.
  const GlobalId far_id = p.id[list.j[q_bond]];
  const GlobalId near_id = p.id[list.i[q_bond]];
  const std::size_t far_k = list.j[q_bond];
  p.x[far_k].z += 10 * r0 * (p.x[far_k].z < 0.125 ? 1 : -1);

  // Small moves: pairs persist; the rebuild re-sorts, so local indices change.
  move_randomly(p, 0.1 * r0, rng);
  std::vector<GlobalId> ids_before = p.id;
  REQUIRE(ns.build(p, d, list));
  CHECK(p.id != ids_before);
  check_layout(list, p.size());

  std::size_t carried = 0, bonds_carried = 0;
  bool ok = true, fresh_ok = true;
  for (std::size_t q = 0; q < list.size(); ++q) {
    const GlobalId a = p.id[list.i[q]], b = p.id[list.j[q]];
    const GlobalId lo = std::min(a, b), hi = std::max(a, b);
    const double sign = b == hi ? 1.0 : -1.0;
    const PairState& s = list.state[q];
    if (with_history.count({lo, hi})) {
      ++carried;
      ok = ok && s.shear.fs == sign * tag(lo, hi) && s.shear.n == sign * Vec3{0, 0, 1};
      if (bonded.count({lo, hi}))
        bonds_carried += s.bond >= 0;
      else
        ok = ok && s.bond < 0;
    } else {
      fresh_ok = fresh_ok && s.shear.fs == Vec3{} && s.bond < 0;
    }
  }
  CHECK(ok);
  CHECK(fresh_ok);
  CHECK(bonds_carried == bonded.size());
  // Every pair with history that is still within range is carried, and every
  // bonded pair (the stretched one too) whatever its separation.
  const PairSet now = all_pairs(p, d, skin);
  std::size_t expected = 0;
  for (const auto& pr : with_history)
    expected += std::binary_search(now.begin(), now.end(), pr) || bonded.count(pr);
  CHECK(carried == expected);
  CHECK(carried > with_history.size() / 2);
  const auto stretched = std::pair{std::min(far_id, near_id), std::max(far_id, near_id)};
  CHECK(!std::binary_search(now.begin(), now.end(), stretched));
  const PairSet listed = listed_pairs(p, list);
  CHECK(std::binary_search(listed.begin(), listed.end(), stretched));
}

TEST_CASE("Two grains growing towards each other touch at the step their radii close the gap",
          "[dem][neighbor]") {
  // Held in place 3.01 mm apart, beyond the 2 mm skin (so not in the list),
  // each growing 10 um a step: the gap closes 20 um a step and the surfaces
  // overlap first at step 151. Growth alone moves no particle, so a list
  // that counted only motion against its skin would never see them meet.
  ThreadCount one_thread(1);
  Simulation sim;
  const Material mat = table1(0.0, 0.0, 0.0);
  const auto m = sim.materials.add(mat);
  const double r = 0.01, dr = 1e-5;
  sim.particles.add(0, {0, 0, 0}, r, mat.density, m);
  sim.particles.add(1, {2 * r + 0.00301, 0, 0}, r, mat.density, m);
  sim.particles.fixed = {1, 1};
  sim.neighbor_search().set_skin(0.002);
  sim.set_time_step(0.2 * sim.rayleigh_time_step());
  sim.initialise();
  std::size_t first = 0;
  for (std::size_t s = 1; s <= 300 && first == 0; ++s) {
    for (double& radius : sim.particles.radius)
      radius += dr;
    sim.neighbor_search().note_growth(dr);
    sim.step();
    if (sim.contacts() > 0)
      first = s;
  }
  CHECK(first == 151);
}

TEST_CASE("Positions set from elsewhere keep the growth since the last build", "[dem][neighbor]") {
  // A distributed run's part of a list (distributed/exchange.cc) starts a new
  // epoch with the positions of the build it came from: the radii grown
  // since that build still count against the skin, as they do in the run
  // that built it.
  Particles p;
  p.add(0, {0, 0, 0}, 0.01, 2650, 0);
  p.add(1, {0.1, 0, 0}, 0.01, 2650, 0);
  NeighborSearch search(0.002, 0);
  PairList list;
  search.build(p, Domain{}, list);
  search.note_growth(0.0006); // 0.6 mm of the 1 mm (half the skin) allowed
  REQUIRE(!search.needs_rebuild(p));
  search.set_positions_at_build(search.positions_at_build(), search.builds());
  CHECK(!search.needs_rebuild(p));
  search.note_growth(0.0006); // 1.2 mm since the build
  CHECK(search.needs_rebuild(p));
}
