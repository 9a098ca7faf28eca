#include "distributed/assemble.h"

#include "dem/bonded_law.h"
#include "dem/boundary_contacts.h"
#include "dem/neighbor_search.h"

#include <algorithm>
#include <numeric>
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

// Appends `n` values made by `item(k)`, k < n, as put_span() writes a span,
// without a vector between.
template <typename T, typename F>
void put_each(Bytes& b, std::size_t n, F&& item) {
  put(b, static_cast<std::uint64_t>(n));
  for (std::size_t k = 0; k < n; ++k)
    put<T>(b, item(k));
}

// This rank's part: owned particles with their positions at the last build,
// computed pairs and their effect records, the bonds it holds or saw break,
// failure events, walls, tallies; written straight into a buffer of its
// final size, so that packing holds this rank's state once more, not twice.
Bytes pack(Simulation& local) {
  const Particles& p = local.particles;
  std::vector<std::uint32_t> owned;
  owned.reserve(p.size());
  for (std::size_t k = 0; k < p.size(); ++k)
    if (!p.is_ghost(k))
      owned.push_back(static_cast<std::uint32_t>(k));
  const PairList& pairs = local.pairs();

  auto* law = dynamic_cast<BondedHertzMindlinLaw*>(&local.pair_interaction());
  std::vector<BondFailureEvent> events;
  std::vector<std::int32_t> bonds;
  std::vector<std::int32_t> records; // the pairs' effect records, in pair order
  if (law) {
    for (const PairState& s : pairs.state) {
      if (s.bond >= 0)
        bonds.push_back(s.bond);
      if (s.effect >= 0)
        records.push_back(s.effect);
    }
    // The bonds that broke here since the last assembly: rank 0 keeps their
    // final state from now on, and this rank's next rebuild drops them
    // (Exchange::keep_own_bonds).
    events = law->take_events();
    for (std::int32_t k : broken_bonds_of(*law, events))
      bonds.push_back(k);
  }
  const StepTallies t = local.tallies();
  const Tallies tallies{t.dissipated, t.work_gravity, law ? law->energy_released() : 0.0};

  std::vector<Bytes> walls;
  for (auto& w : local.boundaries())
    for (BoundaryContacts* c : w->contact_histories())
      walls.push_back(c->export_selected([](GlobalId) { return true; }));

  constexpr std::size_t count = sizeof(std::uint64_t);
  std::size_t size = count + owned.size() * sizeof(Migrant) + count + owned.size() * sizeof(Vec3) +
                     count + pairs.size() * sizeof(PairPart) + count +
                     records.size() * sizeof(PairEffectRecord) + count +
                     bonds.size() * sizeof(BondRecord) + count +
                     events.size() * sizeof(BondFailureEvent) + sizeof(Tallies);
  for (const Bytes& w : walls)
    size += count + w.size();
  Bytes b;
  b.reserve(size);
  put_each<Migrant>(b, owned.size(), [&](std::size_t k) { return migrant(p, owned[k]); });
  const std::vector<Vec3>& xb = local.neighbor_search().positions_at_build();
  put_each<Vec3>(b, owned.size(), [&](std::size_t k) { return xb[owned[k]]; });
  const auto out = local.pair_output();
  std::int32_t record = 0;
  put_each<PairPart>(b, pairs.size(), [&](std::size_t q) {
    PairPart x{p.id[pairs.i[q]], p.id[pairs.j[q]], pairs.state[q], out[q]};
    if (x.state.bond >= 0) // the whole state's store is the serial one
      x.state.bond =
          static_cast<std::int32_t>(law->bonds()[static_cast<std::size_t>(x.state.bond)].serial);
    if (x.state.effect >= 0) // this part's records, in pair order
      x.state.effect = record++;
    return x;
  });
  put_each<PairEffectRecord>(b, records.size(), [&](std::size_t k) {
    return law->effect_records()[static_cast<std::size_t>(records[k])];
  });
  put_each<BondRecord>(b, bonds.size(), [&](std::size_t k) {
    const Bond& bond = law->bonds()[static_cast<std::size_t>(bonds[k])];
    return BondRecord{static_cast<std::int32_t>(bond.serial), bond};
  });
  put_span<BondFailureEvent>(b, events);
  put(b, tallies);
  for (const Bytes& w : walls)
    put_span<std::byte>(b, w);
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
  pairs.i.reserve(pp.size());
  pairs.j.reserve(pp.size());
  pairs.state.reserve(pp.size());
  std::vector<PairOutput> out;
  out.reserve(pp.size());
  for (const PairPart& x : pp) {
    pairs.i.push_back(static_cast<std::uint32_t>(x.a));
    pairs.j.push_back(static_cast<std::uint32_t>(x.b));
    pairs.state.push_back(x.state);
    out.push_back(x.out);
  }
  std::vector<PairPart>().swap(pp);
  index_pairs(whole.particles.size(), pairs);
  whole.set_pair_output(std::move(out));
}

// Rank 0's assembly of the ranks' parts, taken one at a time (add) and
// made into the whole state (finish). The whole state's particles and
// pairs are dropped first: rank 0 then holds its own part, what it has
// read of the parts and the part it reads, never the old whole state too.
class Assembly {
public:
  Assembly(Simulation& local, Simulation& whole)
      : local_(local), whole_(whole),
        law_(dynamic_cast<BondedHertzMindlinLaw*>(&whole.pair_interaction())) {
    // The boundaries' own state is every rank's (their sums are taken over
    // all ranks' contacts every step): rank 0's, with every rank's contacts.
    for (std::size_t k = 0; k < local.boundaries().size(); ++k) {
      MemoryArchive a;
      local.boundaries()[k]->save(a);
      whole.boundaries()[k]->load(a);
    }
    for (auto& w : whole.boundaries())
      for (BoundaryContacts* c : w->contact_histories())
        c->clear();
    whole.particles = Particles{};
    whole.pairs() = PairList{};
    whole.set_pair_output({});
  }

  void add(const Bytes& part) {
    Reader r(part);
    r.append_to(owned_);
    r.append_to(at_build_);
    const std::size_t first = pairs_.size();
    r.append_to(pairs_);
    const auto base = static_cast<std::int32_t>(records_.size());
    r.append_to(records_);
    for (std::size_t q = first; q < pairs_.size(); ++q)
      if (pairs_[q].state.effect >= 0)
        pairs_[q].state.effect += base;
    for (auto n = r.get<std::uint64_t>(); n > 0; --n) {
      const auto b = r.get<BondRecord>();
      law_->bonds()[static_cast<std::size_t>(b.index)] = b.bond;
    }
    r.append_to(events_);
    const auto t = r.get<Tallies>();
    sum_.dissipated += t.dissipated;
    sum_.work_gravity += t.work_gravity;
    released_ += t.released;
    for (auto& w : whole_.boundaries())
      for (BoundaryContacts* c : w->contact_histories())
        c->import(r.get_vector<std::byte>());
  }

  void finish() {
    // Particles in id order, as the serial run with 'sort interval' 0 has them.
    std::vector<std::size_t> order(owned_.size());
    std::iota(order.begin(), order.end(), std::size_t{0});
    std::sort(order.begin(), order.end(),
              [&](std::size_t a, std::size_t b) { return owned_[a].id < owned_[b].id; });
    Particles& p = whole_.particles;
    reserve(p, order.size());
    std::vector<Vec3> xb;
    xb.reserve(order.size());
    for (std::size_t k : order) {
      append_attributes(p, owned_[k]);
      xb.push_back(at_build_[k]);
    }
    std::vector<Migrant>().swap(owned_);
    std::vector<Vec3>().swap(at_build_);
    unpack_pairs(std::move(pairs_), whole_);
    whole_.neighbor_search().set_positions_at_build(std::move(xb),
                                                    local_.neighbor_search().builds());
    whole_.set_tallies(sum_);
    whole_.set_clock(local_.time(), local_.steps_done());
    if (law_) {
      // The serial order: by step, then by pair (lower id, higher id).
      const auto key = [](const BondFailureEvent& e) {
        return std::tuple(e.step, std::min(e.gid_a, e.gid_b), std::max(e.gid_a, e.gid_b));
      };
      std::sort(
          events_.begin(), events_.end(),
          [&](const BondFailureEvent& a, const BondFailureEvent& b) { return key(a) < key(b); });
      law_->append_events(events_);
      law_->effect_records() = std::move(records_);
      law_->set_energy_released(released_);
      // The clock of the next force evaluation, as the ranks' laws will count it.
      law_->set_clock(local_.steps_done() + 1, local_.time() + local_.time_step());
    }
  }

private:
  static void reserve(Particles& p, std::size_t n) {
    p.id.reserve(n);
    for (auto* v : {&p.x, &p.v, &p.w, &p.f, &p.t})
      v->reserve(n);
    for (auto* v : {&p.radius, &p.mass, &p.inertia})
      v->reserve(n);
    p.material.reserve(n);
    p.fixed.reserve(n);
  }

  Simulation& local_;
  Simulation& whole_;
  BondedHertzMindlinLaw* law_;
  std::vector<Migrant> owned_;
  std::vector<Vec3> at_build_;
  std::vector<PairPart> pairs_;
  std::vector<PairEffectRecord> records_;
  std::vector<BondFailureEvent> events_;
  StepTallies sum_;
  double released_ = 0;
};

} // namespace

void drop_loaded_events(Simulation& local) {
  if (BondCarrier* law = local.pair_interaction().bond_carrier())
    law->take_events();
}

void assemble(Simulation& local, Simulation* whole) {
  Bytes mine = pack(local);
  if (!whole) {
    gather_each(std::move(mine), [](Bytes&&) {});
    return;
  }
  Assembly assembly(local, *whole);
  gather_each(std::move(mine), [&](Bytes&& part) {
    const Bytes held = std::move(part); // freed once read
    assembly.add(held);
  });
  assembly.finish();
}

} // namespace cemdem::distributed
