#include "distributed/assemble.h"

#include "dem/bonded_law.h"
#include "dem/boundary_contacts.h"
#include "dem/neighbor_search.h"

#include <algorithm>
#include <span>

namespace cemdem::distributed {

namespace {

struct PairPart {
  GlobalId a, b;
  PairState state;
  PairOutput out;
};

struct Tallies {
  EnergyTally dissipated;
  double work_gravity, released;
};

// This rank's part: owned particles with their positions at the last build,
// computed pairs, the bonds it holds or saw break, failure events, walls,
// tallies.
Bytes pack(Simulation& local, Exchange& exchange) {
  const Particles& p = local.particles;
  std::vector<Migrant> owned;
  std::vector<Vec3> at_build;
  const std::vector<Vec3>& xb = local.neighbor_search().positions_at_build();
  for (std::size_t k = 0; k < p.size(); ++k)
    if (!p.is_ghost(k)) {
      owned.push_back({p.id[k], p.x[k], p.v[k], p.w[k], p.f[k], p.t[k], p.radius[k], p.mass[k],
                       p.inertia[k], p.material[k], p.fixed[k]});
      at_build.push_back(xb[k]);
    }
  const PairList& pairs = local.pairs();
  const auto out = local.pair_output();
  std::vector<PairPart> pp;
  pp.reserve(pairs.size());
  for (std::size_t q = 0; q < pairs.size(); ++q)
    pp.push_back({p.id[pairs.i[q]], p.id[pairs.j[q]], pairs.state[q], out[q]});

  auto* law = dynamic_cast<BondedHertzMindlinLaw*>(&local.pair_interaction());
  std::vector<BondRecord> bonds;
  std::vector<BondFailureEvent> events;
  if (law) {
    events = law->take_events();
    for (const BondFailureEvent& e : events)
      exchange.note_broken(static_cast<std::int32_t>(e.bond));
    for (const PairState& s : pairs.state)
      if (s.bond >= 0)
        bonds.push_back({s.bond, law->bonds()[static_cast<std::size_t>(s.bond)]});
    for (std::int32_t b : exchange.broken_here())
      bonds.push_back({b, law->bonds()[static_cast<std::size_t>(b)]});
  }
  const StepTallies t = local.tallies();
  const Tallies tallies{t.dissipated, t.work_gravity, law ? law->energy_released() : 0.0};

  std::vector<Bytes> walls;
  for (auto& w : local.boundaries())
    for (BoundaryContacts* c : w->contact_histories())
      walls.push_back(c->export_selected([](GlobalId) { return true; }));

  // The buffer at its final size from the start, each part freed once in
  // it: appended to a growing buffer, the parts and the buffer's doubling
  // held up to three times this rank's state.
  const auto span_size = [](const auto& v) {
    return sizeof(std::uint64_t) + std::span(v).size_bytes();
  };
  std::size_t size = span_size(owned) + span_size(at_build) + span_size(pp) + span_size(bonds) +
                     span_size(events) + sizeof(Tallies);
  for (const Bytes& w : walls)
    size += span_size(w);
  Bytes b;
  b.reserve(size);
  const auto move_in = [&b]<typename T>(std::vector<T>& v) {
    put_span<T>(b, v);
    std::vector<T>().swap(v);
  };
  move_in(owned);
  move_in(at_build);
  move_in(pp);
  move_in(bonds);
  move_in(events);
  put(b, tallies);
  for (Bytes& w : walls)
    move_in(w);
  return b;
}

std::size_t index_of(const std::vector<GlobalId>& ids, GlobalId g) {
  return static_cast<std::size_t>(std::lower_bound(ids.begin(), ids.end(), g) - ids.begin());
}

void unpack_pairs(std::vector<PairPart> pp, Simulation& whole) {
  const std::vector<GlobalId>& ids = whole.particles.id;
  for (PairPart& x : pp) {
    x.a = index_of(ids, x.a);
    x.b = index_of(ids, x.b);
  }
  std::sort(pp.begin(), pp.end(), [](const PairPart& u, const PairPart& v) {
    return u.a != v.a ? u.a < v.a : u.b < v.b;
  });
  PairList& pairs = whole.pairs();
  pairs = PairList{};
  std::vector<PairOutput> out;
  out.reserve(pp.size());
  for (const PairPart& x : pp) {
    pairs.i.push_back(static_cast<std::uint32_t>(x.a));
    pairs.j.push_back(static_cast<std::uint32_t>(x.b));
    pairs.state.push_back(x.state);
    out.push_back(x.out);
  }
  index_pairs(whole.particles.size(), pairs);
  whole.set_pair_output(std::move(out));
}

void unpack(const std::vector<Bytes>& parts, Simulation& local, Simulation& into) {
  Simulation* whole = &into;
  // The boundaries' own state is every rank's (their sums are taken over
  // all ranks' contacts every step): rank 0's, with every rank's contacts.
  for (std::size_t k = 0; k < local.boundaries().size(); ++k) {
    MemoryArchive a;
    local.boundaries()[k]->save(a);
    whole->boundaries()[k]->load(a);
  }
  std::vector<Migrant> owned;
  std::vector<Vec3> at_build;
  std::vector<PairPart> pairs;
  std::vector<BondFailureEvent> events;
  StepTallies sum;
  double released = 0;
  auto* law = dynamic_cast<BondedHertzMindlinLaw*>(&whole->pair_interaction());
  for (auto& w : whole->boundaries())
    for (BoundaryContacts* c : w->contact_histories())
      c->clear();
  for (const Bytes& part : parts) {
    Reader r(part);
    for (const Migrant& m : r.get_vector<Migrant>())
      owned.push_back(m);
    for (const Vec3& x : r.get_vector<Vec3>())
      at_build.push_back(x);
    for (const PairPart& x : r.get_vector<PairPart>())
      pairs.push_back(x);
    for (const BondRecord& b : r.get_vector<BondRecord>())
      law->bonds()[static_cast<std::size_t>(b.index)] = b.bond;
    for (const BondFailureEvent& e : r.get_vector<BondFailureEvent>())
      events.push_back(e);
    const auto t = r.get<Tallies>();
    sum.dissipated += t.dissipated;
    sum.work_gravity += t.work_gravity;
    released += t.released;
    for (auto& w : whole->boundaries())
      for (BoundaryContacts* c : w->contact_histories())
        c->import(r.get_vector<std::byte>());
  }
  // Particles in id order, as the serial run with 'sort interval' 0 has them.
  std::vector<std::size_t> order(owned.size());
  for (std::size_t k = 0; k < order.size(); ++k)
    order[k] = k;
  std::sort(order.begin(), order.end(),
            [&](std::size_t a, std::size_t b) { return owned[a].id < owned[b].id; });
  Particles p;
  std::vector<Vec3> xb;
  for (std::size_t k : order) {
    append_attributes(p, owned[k]);
    xb.push_back(at_build[k]);
  }
  whole->particles = std::move(p);
  unpack_pairs(std::move(pairs), *whole);
  whole->neighbor_search().set_positions_at_build(std::move(xb), local.neighbor_search().builds());
  whole->set_tallies(sum);
  whole->set_clock(local.time(), local.steps_done());
  if (law) {
    // The serial order: by step, then by pair (lower id, higher id).
    const auto key = [](const BondFailureEvent& e) {
      return std::tuple(e.step, std::min(e.gid_a, e.gid_b), std::max(e.gid_a, e.gid_b));
    };
    std::sort(
        events.begin(), events.end(),
        [&](const BondFailureEvent& a, const BondFailureEvent& b) { return key(a) < key(b); });
    law->append_events(events);
    law->set_energy_released(released);
    // The clock of the next force evaluation, as the ranks' laws will count it.
    law->set_clock(local.steps_done() + 1, local.time() + local.time_step());
  }
}

} // namespace

void assemble(Simulation& local, Exchange& exchange, Simulation* whole) {
  const std::vector<Bytes> parts = gather(pack(local, exchange));
  if (whole)
    unpack(parts, local, *whole);
}

} // namespace cemdem::distributed
