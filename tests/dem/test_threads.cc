// The trajectory does not depend on the number of threads.
// A dense, overlapping, frictional and damped packing with walls, gravity,
// list rebuilds and re-sorting runs 1000 steps on 1 and on 2 threads; the
// states must be identical bit for bit.

#include "packing.h"
#include "support.h"

#include "dem/hertz_mindlin_law.h"
#include "dem/plane_wall.h"
#include "dem/simulation.h"

#include <catch2/catch.hpp>

#include <cstring>
#include <memory>
#include <numeric>
#include <omp.h>
#include <vector>

using namespace cemdem;
using namespace cemdem::test;

namespace {

struct State {
  std::vector<GlobalId> id;
  std::vector<Vec3> x, v, w;
  EnergyBalance energy;
  std::size_t builds = 0, contacts = 0;
  Vec3 floor_force;
};

State run_dense_packing(int threads, KernelIsa isa = KernelIsa::widest) {
  ThreadCount tc(threads);
  Simulation sim;
  auto law = std::make_unique<HertzMindlinLaw>();
  law->set_kernel_isa(isa);
  sim.set_pair_interaction(std::move(law));
  const auto m = sim.materials.add(table1(0.3, 0.1, 0.1));
  Rng rng(77);
  LatticeSpec spec;
  spec.nx = 14;
  spec.ny = 12;
  spec.nz = 12;
  spec.r0 = 0.01;
  spec.spacing = 1.96 * spec.r0; // overlapping neighbors: a packing under pressure
  spec.polydispersity = 0.02;
  spec.jitter = 0.001 * spec.r0;
  spec.speed = 0.05;
  spec.spin = 5;
  add_lattice(sim, m, spec, rng);
  const double lx = spec.nx * spec.spacing, ly = spec.ny * spec.spacing;
  sim.domain.lo = {0, 0, 0};
  sim.domain.hi = {lx, ly, 1};
  sim.domain.periodic = {true, true, false};
  sim.gravity = {0, 0, -9.81};
  sim.add_boundary(std::make_unique<PlaneWall>("floor", Vec3{0, 0, 0.002}, Vec3{0, 0, 1}, m));
  sim.add_boundary(std::make_unique<PlaneWall>("lid", Vec3{0, 0, spec.nz * spec.spacing - 0.002},
                                               Vec3{0, 0, -1}, m, Vec3{0, 0, -0.05}));
  sim.neighbor_search().set_skin(0.05 * spec.r0);
  sim.neighbor_search().set_sort_interval(2);
  sim.set_time_step(0.2 * sim.rayleigh_time_step());
  sim.initialise();
  sim.run(1000);
  State s;
  s.id = sim.particles.id;
  s.x = sim.particles.x;
  s.v = sim.particles.v;
  s.w = sim.particles.w;
  s.energy = sim.energy();
  s.builds = sim.neighbor_builds();
  s.contacts = sim.contacts();
  s.floor_force = sim.boundaries()[0]->force();
  return s;
}

// An n^3 lattice of moving, spinning spheres at 1.97 radii: contacts, and
// pairs in the list but apart.
LatticeSpec loose_lattice(int n) {
  LatticeSpec spec;
  spec.nx = spec.ny = spec.nz = n;
  spec.r0 = 0.01;
  spec.spacing = 1.97 * spec.r0;
  spec.polydispersity = 0.03;
  spec.jitter = 0.002 * spec.r0;
  spec.speed = 0.05;
  spec.spin = 5;
  return spec;
}

// 20 steps of such a lattice, so that pairs carry shear histories.
void run_in(Simulation& sim, const LatticeSpec& spec) {
  sim.neighbor_search().set_skin(0.2 * spec.r0);
  sim.set_time_step(0.2 * sim.rayleigh_time_step());
  sim.initialise();
  sim.run(20);
}

// A 16^3 loose lattice of one material under the Hertz-Mindlin law, run in:
// shear histories, and pairs that are in the list but apart.
void run_in_loose_lattice(Simulation& sim, std::uint64_t seed) {
  sim.set_pair_interaction(std::make_unique<HertzMindlinLaw>());
  const auto m = sim.materials.add(table1(0.3, 0.1, 0.1));
  Rng rng(seed);
  const LatticeSpec spec = loose_lattice(16);
  add_lattice(sim, m, spec, rng);
  run_in(sim, spec);
}

template <typename T>
bool same_bits(const std::vector<T>& a, const std::vector<T>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(T)) == 0;
}

} // namespace

TEST_CASE("One and two threads give the identical trajectory", "[dem][threads]") {
  const State one = run_dense_packing(1);
  const State two = run_dense_packing(2);
  {
    ThreadCount tc(2);
    INFO("OpenMP gives " << omp_get_max_threads() << " threads when 2 are asked for");
    CHECK(omp_get_max_threads() == 2);
  }
  INFO(one.id.size() << " particles, " << one.contacts << " contacts, " << one.builds
                     << " list builds");
  // The run is a real test: many contacts, several rebuilds and re-sorts.
  CHECK(one.id.size() == 14 * 12 * 12);
  CHECK(one.contacts > 2 * one.id.size());
  CHECK(one.builds >= 3);
  CHECK(one.id == two.id);
  CHECK(same_bits(one.x, two.x));
  CHECK(same_bits(one.v, two.v));
  CHECK(same_bits(one.w, two.w));
  CHECK(one.builds == two.builds);
  CHECK(one.contacts == two.contacts);
  CHECK(std::memcmp(&one.energy, &two.energy, sizeof(EnergyBalance)) == 0);
  CHECK(std::memcmp(&one.floor_force, &two.floor_force, sizeof(Vec3)) == 0);
}

// The vectorised contact kernel exists once per instruction set (SSE2, AVX2,
// AVX-512); each lane does the scalar law's IEEE operations in its order, so a
// run must not depend on which one the machine picks.
TEST_CASE("Every instruction set of the contact kernel gives the identical trajectory",
          "[dem][threads]") {
  const State widest = run_dense_packing(1);
  for (KernelIsa isa : {KernelIsa::sse2, KernelIsa::avx2, KernelIsa::avx512}) {
    if (!cpu_supports(isa))
      continue;
    const State s = run_dense_packing(1, isa);
    INFO("kernel " << to_string(isa));
    CHECK(same_bits(widest.x, s.x));
    CHECK(same_bits(widest.v, s.v));
    CHECK(same_bits(widest.w, s.w));
    CHECK(std::memcmp(&widest.energy, &s.energy, sizeof(EnergyBalance)) == 0);
  }
}

// On one thread the kernel adds each pair to its particles as it computes it
// (HertzMindlinLaw::compute_and_assign); the gather (compute(), then
// assign_pair_forces(), what more threads do) sums the outputs per particle
// afterwards. Both add a particle's pairs in increasing pair order, so the
// forces and torques must agree bit for bit, on every instruction set.
TEST_CASE("Adding the pairs in the kernel gives the bits of the gather", "[dem][threads]") {
  Simulation sim;
  run_in_loose_lattice(sim, 9);
  REQUIRE(sim.pairs().size() > 4 * kPairChunk); // the two-thread path runs in parallel

  const double dt = sim.time_step();
  for (KernelIsa isa : {KernelIsa::sse2, KernelIsa::avx2, KernelIsa::avx512}) {
    if (!cpu_supports(isa))
      continue;
    INFO("kernel " << to_string(isa));
    HertzMindlinLaw law;
    law.set_kernel_isa(isa);
    PairList pairs_g = sim.pairs();
    Particles gathered = sim.particles;
    std::vector<PairOutput> out_g(pairs_g.size());
    EnergyTally e_g;
    law.compute(gathered, sim.domain, sim.materials, pairs_g, dt, out_g, e_g);
    assign_pair_forces(pairs_g, out_g, gathered);
    std::size_t forced = 0;
    for (const Vec3& f : gathered.f)
      forced += norm2(f) > 0;
    CHECK(forced > gathered.size() / 2);
    for (int threads : {1, 2}) {
      INFO(threads << " thread(s)");
      PairList pairs = sim.pairs();
      Particles p = sim.particles;
      std::vector<PairOutput> out(pairs.size());
      EnergyTally e;
      {
        ThreadCount tc(threads);
        law.compute_and_assign(p, sim.domain, sim.materials, pairs, dt, out, e);
      }
      CHECK(same_bits(p.f, gathered.f));
      CHECK(same_bits(p.t, gathered.t));
      CHECK(same_bits(out, out_g));
      CHECK(std::memcmp(&e, &e_g, sizeof e) == 0);
    }
  }
}

// A rank of a distributed run gathers its particles' forces from the
// outputs it computed and those it received, each where it is
// (distributed/exchange.h): that must be the gather of the same outputs in
// one array, bit for bit, on one thread and two.
TEST_CASE("The gather from two arrays of outputs gives the bits of the gather from one",
          "[dem][threads]") {
  Simulation sim;
  run_in_loose_lattice(sim, 9);
  const PairList& pairs = sim.pairs();
  REQUIRE(pairs.size() > 4 * kPairChunk);
  HertzMindlinLaw law;
  Particles p = sim.particles;
  std::vector<PairOutput> out(pairs.size());
  EnergyTally e;
  PairList computed = pairs;
  law.compute(p, sim.domain, sim.materials, computed, sim.time_step(), out, e);
  Particles one = p;
  assign_pair_forces(pairs, out, one);

  // Every third output elsewhere, in reverse order; the others here, shuffled
  // by a fixed stride.
  constexpr std::uint32_t kElsewhere = 0x80000000u;
  std::vector<std::uint32_t> from(pairs.size());
  std::vector<PairOutput> here, there;
  std::vector<std::uint32_t> elsewhere;
  for (std::uint32_t q = 0; q < pairs.size(); ++q)
    if (q % 3 == 0)
      elsewhere.push_back(q);
  for (std::size_t k = elsewhere.size(); k-- > 0;) {
    from[elsewhere[k]] = kElsewhere | static_cast<std::uint32_t>(there.size());
    there.push_back(out[elsewhere[k]]);
  }
  std::vector<std::uint32_t> local;
  for (std::uint32_t q = 0; q < pairs.size(); ++q)
    if (q % 3 != 0)
      local.push_back(q);
  REQUIRE(std::gcd(std::size_t{7919}, local.size()) == 1); // the stride is a permutation
  here.resize(local.size());
  for (std::size_t k = 0; k < local.size(); ++k) {
    const std::size_t slot = (k * 7919) % local.size();
    here[slot] = out[local[k]];
    from[local[k]] = static_cast<std::uint32_t>(slot);
  }
  for (int threads : {1, 2}) {
    INFO(threads << " thread(s)");
    Particles two = p;
    {
      ThreadCount tc(threads);
      assign_pair_forces(pairs, from, kElsewhere, here, there, two);
    }
    CHECK(same_bits(two.f, one.f));
    CHECK(same_bits(two.t, one.t));
  }
  std::size_t forced = 0;
  for (const Vec3& f : one.f)
    forced += norm2(f) > 0;
  CHECK(forced > one.size() / 2);
}

// The cemented law computes its unbonded pairs in place, through an index
// list (HertzMindlinLaw::compute_subset). That must be the kernel run on the
// sub-list of those pairs, bit for bit, and must leave every other pair alone.
TEST_CASE("The contact kernel on a subset of the pairs is the kernel on their sub-list",
          "[dem][threads]") {
  Simulation sim;
  run_in_loose_lattice(sim, 5);

  const PairList base = sim.pairs();
  // Every third pair, and runs of neighbors: the subset spans several chunks.
  std::vector<std::uint32_t> idx;
  for (std::uint32_t q = 0; q < base.size(); ++q)
    if (q % 3 == 0 || (q / 500) % 2 == 1)
      idx.push_back(q);
  REQUIRE(idx.size() > 2 * kPairChunk);

  PairList sub;
  for (std::uint32_t q : idx) {
    sub.i.push_back(base.i[q]);
    sub.j.push_back(base.j[q]);
    sub.state.push_back(base.state[q]);
    sub.touching.push_back(base.touching[q]);
  }
  HertzMindlinLaw law;
  const double dt = sim.time_step();
  std::vector<PairOutput> sub_out(idx.size());
  EnergyTally sub_e;
  law.compute(sim.particles, sim.domain, sim.materials, sub, dt, sub_out, sub_e);

  PairList in_place = base;
  const PairOutput sentinel{{1, 2, 3}, {4, 5, 6}, {7, 8, 9}};
  std::vector<PairOutput> out(base.size(), sentinel);
  EnergyTally e;
  law.compute_subset(sim.particles, sim.domain, sim.materials, in_place, idx, dt, out, e);

  CHECK(std::memcmp(&e, &sub_e, sizeof e) == 0);
  std::size_t k = 0, wrong = 0, touched_outside = 0, touching = 0;
  for (std::uint32_t q = 0; q < base.size(); ++q) {
    if (k < idx.size() && idx[k] == q) {
      touching += sub.touching[k];
      // A pair apart before and now keeps its (zero) output untouched.
      const bool out_same = !sub.touching[k] && !base.touching[q]
                                ? std::memcmp(&out[q], &sentinel, sizeof sentinel) == 0
                                : std::memcmp(&out[q], &sub_out[k], sizeof sentinel) == 0;
      wrong += !out_same ||
               std::memcmp(&in_place.state[q], &sub.state[k], sizeof(PairState)) != 0 ||
               in_place.touching[q] != sub.touching[k];
      ++k;
    } else {
      touched_outside += std::memcmp(&out[q], &sentinel, sizeof sentinel) != 0 ||
                         std::memcmp(&in_place.state[q], &base.state[q], sizeof(PairState)) != 0 ||
                         in_place.touching[q] != base.touching[q];
    }
  }
  CHECK(touching > 0);
  CHECK(touching < idx.size()); // some pairs of the subset are apart
  CHECK(wrong == 0);
  CHECK(touched_outside == 0);
}

// With one material the kernel splats its constants; with several it gathers
// them per lane. Every instruction set shares that code, so the check is
// against the scalar law: each touching pair's force and shear history, from
// hertz::force() on touching_pair()'s kinematics, to round-off (the kernel
// forms the relative velocity in another order, so the last bits may differ).
TEST_CASE("With two materials the contact kernel is the scalar law to round-off",
          "[dem][threads]") {
  Simulation sim;
  sim.set_pair_interaction(std::make_unique<HertzMindlinLaw>());
  const auto m0 = sim.materials.add(table1(0.3, 0.1, 0.1));
  Material other = table1(0.5, 0.3, 0.2);
  other.name = "other";
  other.shear_modulus = 8.7e9; // same density: the masses stay those of m0's lattice
  other.poisson_ratio = 0.2;
  const auto m1 = sim.materials.add(other);
  Rng rng(11);
  const LatticeSpec spec = loose_lattice(12);
  add_lattice(sim, m0, spec, rng);
  for (std::size_t k = 0; k < sim.particles.size(); k += 3)
    sim.particles.material[k] = m1;
  run_in(sim, spec); // shear histories, some in slip

  const Particles& p = sim.particles;
  const PairList before = sim.pairs();
  PairList pairs = before;
  std::vector<PairOutput> out(pairs.size());
  EnergyTally e;
  const double dt = sim.time_step();
  HertzMindlinLaw law;
  law.compute(p, sim.domain, sim.materials, pairs, dt, out, e);

  std::size_t touching = 0, mixed = 0, wrong = 0;
  double f_max = 0, fs_max = 0;
  for (std::size_t q = 0; q < pairs.size(); ++q)
    f_max = std::max(f_max, norm(out[q].force));
  for (std::size_t q = 0; q < pairs.size(); ++q) {
    PairGeometry g{pairs.i[q], pairs.j[q], {}, 0};
    g.d = sim.domain.minimum_image(p.x[g.j] - p.x[g.i]);
    g.dist2 = norm2(g.d);
    PairContact c;
    if (!touching_pair(p, g, c)) {
      wrong += norm2(out[q].force) != 0;
      continue;
    }
    ++touching;
    mixed += p.material[g.i] != p.material[g.j];
    ShearHistory h = before.state[q].shear;
    const ContactResult r =
        hertz::force(c.kin, sim.materials.pair(p.material[g.i], p.material[g.j]), dt, h);
    fs_max = std::max(fs_max, norm(h.fs));
    wrong += !(norm(out[q].force - r.force) <= 1e-12 * f_max) ||
             !(norm(pairs.state[q].shear.fs - h.fs) <= 1e-12 * f_max) ||
             !(std::abs(pairs.state[q].shear.ks - h.ks) <= 1e-12 * h.ks);
  }
  INFO(touching << " touching pairs, " << mixed << " of two materials");
  CHECK(mixed > 100);
  CHECK(touching > mixed);
  CHECK(fs_max > 0);
  CHECK(wrong == 0);
}
