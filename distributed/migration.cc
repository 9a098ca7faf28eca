// The rebuild of a distributed run: migration, ghosts, pair lists.
#include "distributed/exchange.h"

#include "base/error.h"
#include "dem/bonded_law.h"
#include "dem/boundary_contacts.h"
#include "dem/neighbor_search.h"
#include "dem/plane_wall.h"

#include <algorithm>
#include <numeric>
#include <unordered_map>
#include <unordered_set>

namespace cemdem::distributed {

void reserve_attributes(Particles& p, std::size_t n) {
  p.id.reserve(n);
  for (auto* v : {&p.x, &p.v, &p.w, &p.f, &p.t})
    v->reserve(n);
  for (auto* v : {&p.radius, &p.mass, &p.inertia})
    v->reserve(n);
  p.material.reserve(n);
  p.fixed.reserve(n);
}

void append_attributes(Particles& p, const Migrant& m) {
  p.id.push_back(m.id);
  p.x.push_back(m.x);
  p.v.push_back(m.v);
  p.w.push_back(m.w);
  p.f.push_back(m.f);
  p.t.push_back(m.t);
  p.radius.push_back(m.radius);
  p.mass.push_back(m.mass);
  p.inertia.push_back(m.inertia);
  p.material.push_back(m.material);
  p.fixed.push_back(m.fixed);
}

Migrant migrant(const Particles& p, std::size_t k) {
  return {p.id[k],     p.x[k],    p.v[k],       p.w[k],        p.f[k],    p.t[k],
          p.radius[k], p.mass[k], p.inertia[k], p.material[k], p.fixed[k]};
}

namespace {

void append(Particles& p, const Migrant& m, std::uint8_t ghost) {
  append_attributes(p, m);
  p.ghost.push_back(ghost);
}

// Index of global id g among the sorted ids, or ids.size().
std::size_t index_of(const std::vector<GlobalId>& ids, GlobalId g) {
  const auto it = std::lower_bound(ids.begin(), ids.end(), g);
  return it != ids.end() && *it == g ? static_cast<std::size_t>(it - ids.begin()) : ids.size();
}

BondedHertzMindlinLaw* bonded_law(Simulation& sim) {
  return dynamic_cast<BondedHertzMindlinLaw*>(&sim.pair_interaction());
}

// What rank `r` sent in a migration: its particles to `staying`, their
// pairs to `kept`, with the bonds and effect records those carry joining
// this rank's stores, and its wall contacts.
void take_arrivals(Simulation& sim, BondedHertzMindlinLaw* law, Reader& r,
                   std::vector<PairRecord>& kept, std::vector<Migrant>& staying) {
  for (const Migrant& m : r.get_vector<Migrant>())
    staying.push_back(m);
  const std::size_t first = kept.size();
  r.append_to(kept);
  // The bonds join this rank's store; their pairs index them there.
  std::unordered_map<std::int32_t, std::int32_t> local;
  for (const BondRecord& b : r.get_vector<BondRecord>()) {
    local[b.index] = static_cast<std::int32_t>(law->bonds().size());
    law->bonds().push_back(b.bond);
  }
  for (std::size_t q = first; q < kept.size(); ++q)
    if (kept[q].state.bond >= 0)
      kept[q].state.bond = local.at(kept[q].state.bond);
  // The effect records likewise, after those this rank holds.
  const std::vector<PairEffectRecord> records = r.get_vector<PairEffectRecord>();
  if (!records.empty()) {
    std::vector<PairEffectRecord>& store = law->effect_records();
    const auto base = static_cast<std::int32_t>(store.size());
    store.insert(store.end(), records.begin(), records.end());
    for (std::size_t q = first; q < kept.size(); ++q)
      if (kept[q].state.effect >= 0)
        kept[q].state.effect += base;
  }
  for (auto& b : sim.boundaries())
    for (BoundaryContacts* c : b->contact_histories())
      c->import(r.get_vector<std::byte>());
}

} // namespace

void Exchange::migrate(Simulation& sim, std::vector<PairRecord>& kept,
                       std::vector<Migrant>& staying) {
  const int me = rank(), n_ranks = ranks();
  Particles& p = sim.particles;
  const std::size_t n = p.size();
  std::vector<int> dest(n, -1);
  for (std::size_t k = 0; k < n; ++k) {
    if (p.is_ghost(k))
      continue;
    if (sim.domain.any_periodic())
      p.x[k] = sim.domain.wrap(p.x[k]);
    dest[k] = cuts_.owner(p.x[k]);
  }
  // Per destination: the particles, the pairs they compute, their bonds,
  // then each wall's contacts.
  std::vector<std::vector<Migrant>> go(n_ranks);
  staying.reserve(static_cast<std::size_t>(std::count(dest.begin(), dest.end(), me)));
  for (std::size_t k = 0; k < n; ++k)
    if (dest[k] >= 0) {
      if (dest[k] == me)
        staying.push_back(migrant(p, k));
      else
        go[dest[k]].push_back(migrant(p, k));
    }
  std::vector<std::vector<PairRecord>> pairs_to(n_ranks);
  std::vector<std::vector<BondRecord>> bonds_to(n_ranks);
  std::vector<std::vector<PairEffectRecord>> records_to(n_ranks);
  BondedHertzMindlinLaw* law = bonded_law(sim);
  const PairList& pairs = sim.pairs();
  kept.reserve(static_cast<std::size_t>(
      std::count_if(pairs.state.begin(), pairs.state.end(),
                    [](const PairState& s) { return s.carries_history(); })));
  for (std::size_t q = 0; q < pairs.size(); ++q) {
    const PairState& s = pairs.state[q];
    if (!s.carries_history())
      continue;
    const PairRecord r{p.id[pairs.i[q]], p.id[pairs.j[q]], s};
    const int d = dest[pairs.i[q]];
    if (d == me) {
      kept.push_back(r);
      continue;
    }
    pairs_to[d].push_back(r);
    if (s.bond >= 0) {
      // Known by its serial index between ranks.
      const Bond& b = law->bonds()[static_cast<std::size_t>(s.bond)];
      pairs_to[d].back().state.bond = static_cast<std::int32_t>(b.serial);
      bonds_to[d].push_back({static_cast<std::int32_t>(b.serial), b});
    }
    if (s.effect >= 0) {
      pairs_to[d].back().state.effect = static_cast<std::int32_t>(records_to[d].size());
      records_to[d].push_back(law->effect_records()[static_cast<std::size_t>(s.effect)]);
    }
  }
  std::vector<Bytes> out(n_ranks);
  for (int d = 0; d < n_ranks; ++d) {
    if (d == me)
      continue;
    put_span<Migrant>(out[d], go[d]);
    put_span<PairRecord>(out[d], pairs_to[d]);
    put_span<BondRecord>(out[d], bonds_to[d]);
    put_span<PairEffectRecord>(out[d], records_to[d]);
    const auto to_d = [&](GlobalId g) {
      const std::size_t k = index_of(p.id, g);
      return k < n && dest[k] == d;
    };
    for (auto& b : sim.boundaries())
      for (BoundaryContacts* c : b->contact_histories())
        put_span<std::byte>(out[d], c->export_selected(to_d));
  }
  const std::vector<Bytes> in = all_to_all(out);
  for (int s = 0; s < n_ranks; ++s)
    if (s != me) {
      Reader r(in[s]);
      take_arrivals(sim, law, r, kept, staying);
    }
}

void Exchange::make_ghosts(Simulation& sim, std::vector<Migrant> owned) {
  const int me = rank(), n_ranks = ranks();
  // The owned particles are `owned` since the migration: the old store goes
  // first, so that a rebuild holds the particles twice at most, not three times.
  sim.particles = Particles{};
  std::sort(owned.begin(), owned.end(),
            [](const Migrant& a, const Migrant& b) { return a.id < b.id; });
  // Each owned particle to every rank whose box is within the ghost width.
  std::vector<Bytes> out(n_ranks);
  std::vector<std::vector<GlobalId>> sent(n_ranks);
  {
    std::vector<std::vector<Migrant>> to(n_ranks);
    std::vector<int> near;
    for (const Migrant& m : owned) {
      near.clear();
      cuts_.ghost_ranks(m.x, width_, near);
      for (int d : near)
        to[d].push_back(m);
    }
    for (int d = 0; d < n_ranks; ++d)
      if (d != me) {
        put_span<Migrant>(out[d], to[d]);
        for (const Migrant& m : to[d])
          sent[d].push_back(m.id);
      }
  }
  std::vector<Bytes> in = all_to_all(out);
  std::vector<Bytes>().swap(out);

  // Owned and ghosts together in increasing id.
  struct Entry {
    Migrant m;
    int owner;
  };
  std::vector<Entry> all;
  std::size_t arriving = 0;
  for (int s = 0; s < n_ranks; ++s)
    if (s != me)
      arriving += in[s].size() / sizeof(Migrant);
  all.reserve(owned.size() + arriving);
  for (const Migrant& m : owned)
    all.push_back({m, me});
  owned_ = owned.size();
  std::vector<Migrant>().swap(owned);
  for (int s = 0; s < n_ranks; ++s)
    if (s != me) {
      for (const Migrant& m : Reader(in[s]).get_vector<Migrant>())
        all.push_back({m, s});
      Bytes().swap(in[s]);
    }
  std::sort(all.begin(), all.end(), [](const Entry& a, const Entry& b) { return a.m.id < b.m.id; });
  for (std::size_t k = 1; k < all.size(); ++k)
    if (all[k - 1].m.id == all[k].m.id)
      throw Error("distributed: particle " + std::to_string(all[k].m.id) +
                  " is owned by two ranks");
  Particles p;
  reserve_attributes(p, all.size());
  p.ghost.reserve(all.size());
  owner_.clear();
  owner_.reserve(all.size());
  for (const Entry& e : all) {
    append(p, e.m, e.owner == me ? 0 : 1);
    owner_.push_back(e.owner);
  }
  std::vector<Entry>().swap(all);
  sim.particles = std::move(p);

  // The refresh lists in message order: each sender packed in increasing
  // id, which the local order keeps.
  const std::vector<GlobalId>& ids = sim.particles.id;
  send_ghosts_.assign(n_ranks, {});
  recv_ghosts_.assign(n_ranks, {});
  for (int d = 0; d < n_ranks; ++d)
    for (GlobalId g : sent[d])
      send_ghosts_[d].push_back(static_cast<std::uint32_t>(index_of(ids, g)));
  for (std::size_t k = 0; k < owner_.size(); ++k)
    if (owner_[k] != me)
      recv_ghosts_[owner_[k]].push_back(static_cast<std::uint32_t>(k));
  ghost_send_counts_.assign(n_ranks, 0);
  ghost_recv_counts_.assign(n_ranks, 0);
  for (int d = 0; d < n_ranks; ++d) {
    ghost_send_counts_[d] = static_cast<int>(send_ghosts_[d].size()) * 9;
    ghost_recv_counts_[d] = static_cast<int>(recv_ghosts_[d].size()) * 9;
  }
}

void Exchange::make_lists(Simulation& sim, std::vector<PairRecord> kept) {
  Particles& p = sim.particles;
  const std::size_t n = p.size();
  // The old list lives on in `kept`: freed before the search makes the new one.
  sim.pairs() = PairList{};
  // The history in local indices, as the search takes it over.
  PairList history;
  history.i.reserve(kept.size());
  history.j.reserve(kept.size());
  history.state.reserve(kept.size());
  std::size_t bonded_before = 0;
  for (const PairRecord& r : kept) {
    const std::size_t a = index_of(p.id, r.a), b = index_of(p.id, r.b);
    if (r.state.bond >= 0)
      ++bonded_before;
    if (a == n || b == n)
      continue;
    history.i.push_back(static_cast<std::uint32_t>(a));
    history.j.push_back(static_cast<std::uint32_t>(b));
    history.state.push_back(r.state);
  }
  std::vector<PairRecord>().swap(kept);
  // The particles are not those of the last build: a new epoch for the
  // boundaries' lists (dem/boundary.h).
  sim.neighbor_search().set_positions_at_build({}, sim.neighbor_search().builds());
  // This rank computes the pairs whose lower id it owns: those of the list
  // over its owned grains and ghosts whose i it owns, the list freed after.
  PairList& computed = sim.pairs();
  std::size_t bonded_after = 0;
  {
    PairList all;
    all.i = std::move(history.i);
    all.j = std::move(history.j);
    all.state = std::move(history.state);
    sim.neighbor_search().build(p, sim.domain, all);
    const auto own = static_cast<std::size_t>(
        std::count_if(all.i.begin(), all.i.end(), [&](std::uint32_t i) { return !p.is_ghost(i); }));
    computed.i.reserve(own);
    computed.j.reserve(own);
    computed.state.reserve(own);
    for (std::size_t q = 0; q < all.size(); ++q)
      if (!p.is_ghost(all.i[q])) {
        computed.i.push_back(all.i[q]);
        computed.j.push_back(all.j[q]);
        computed.state.push_back(all.state[q]);
        bonded_after += all.state[q].bond >= 0;
      }
  }
  if (bonded_after != bonded_before)
    throw Error("distributed: " + std::to_string(bonded_before - bonded_after) +
                " bonded pairs are farther apart than the ghost layer (" + std::to_string(width_) +
                " m); their bonds would be lost");
  index_pairs(n, computed);
  keep_own_bonds(sim);
  exchange_remote_pairs(sim);
}

void Exchange::take_list(Simulation& sim, const std::vector<PairRecord>& pairs) {
  const Particles& p = sim.particles;
  PairList& computed = sim.pairs();
  computed = PairList{};
  for (const PairRecord& r : pairs) {
    const std::size_t a = index_of(p.id, r.a), b = index_of(p.id, r.b);
    if (a == p.size() || b == p.size())
      throw Error("distributed: pair (" + std::to_string(r.a) + ", " + std::to_string(r.b) +
                  ") reaches beyond the ghost layer (" + std::to_string(width_) + " m)");
    computed.i.push_back(static_cast<std::uint32_t>(a));
    computed.j.push_back(static_cast<std::uint32_t>(b));
    computed.state.push_back(r.state);
  }
  index_pairs(p.size(), computed);
  keep_own_bonds(sim);
  exchange_remote_pairs(sim);
}

void Exchange::keep_own_bonds(Simulation& sim) {
  BondedHertzMindlinLaw* law = bonded_law(sim);
  if (!law)
    return;
  std::vector<Bond>& store = law->bonds();
  std::vector<Bond> own;
  own.reserve(
      static_cast<std::size_t>(std::count_if(sim.pairs().state.begin(), sim.pairs().state.end(),
                                             [](const PairState& s) { return s.bond >= 0; })));
  for (PairState& s : sim.pairs().state)
    if (s.bond >= 0) {
      own.push_back(store[static_cast<std::size_t>(s.bond)]);
      s.bond = static_cast<std::int32_t>(own.size() - 1);
    }
  // A bond that broke here is the pair's no more, but its final state is
  // the output's until it takes the failure event (distributed/assemble.cc).
  for (std::int32_t k : broken_bonds_of(*law, law->events()))
    own.push_back(store[static_cast<std::size_t>(k)]);
  store = std::move(own);
}

std::vector<std::int32_t> broken_bonds_of(const BondedHertzMindlinLaw& law,
                                          std::span<const BondFailureEvent> events) {
  std::vector<std::int32_t> found;
  if (events.empty())
    return found;
  std::unordered_set<std::uint32_t> failed;
  for (const BondFailureEvent& e : events)
    failed.insert(e.bond);
  const std::vector<Bond>& store = law.bonds();
  for (std::size_t k = 0; k < store.size(); ++k)
    if (!store[k].intact() && failed.contains(store[k].serial))
      found.push_back(static_cast<std::int32_t>(k));
  return found;
}

void Exchange::exchange_remote_pairs(Simulation& sim) {
  const int me = rank(), n_ranks = ranks();
  const Particles& p = sim.particles;
  const PairList& computed = sim.pairs();
  send_outputs_.assign(n_ranks, {});
  std::vector<std::vector<std::array<GlobalId, 2>>> ids_to(n_ranks);
  for (std::size_t q = 0; q < computed.size(); ++q) {
    const int d = owner_[computed.j[q]];
    if (d != me) {
      send_outputs_[d].push_back(static_cast<std::uint32_t>(q));
      ids_to[d].push_back({p.id[computed.i[q]], p.id[computed.j[q]]});
    }
  }
  std::vector<Bytes> out(n_ranks);
  for (int d = 0; d < n_ranks; ++d)
    if (d != me)
      put_span<std::array<GlobalId, 2>>(out[d], ids_to[d]);
  const std::vector<Bytes> in = all_to_all(out);

  // The gather list: the computed pairs and those whose outputs come in,
  // ordered by (i, j) as one serial list would be.
  struct Entry {
    std::uint32_t i, j, from;
  };
  std::vector<Entry> e;
  e.reserve(computed.size());
  for (std::size_t q = 0; q < computed.size(); ++q)
    e.push_back({computed.i[q], computed.j[q], static_cast<std::uint32_t>(q)});
  out_send_counts_.assign(n_ranks, 0);
  out_recv_counts_.assign(n_ranks, 0);
  std::uint32_t slot = 0;
  for (int s = 0; s < n_ranks; ++s) {
    if (s == me)
      continue;
    Reader r(in[s]);
    const auto ids = r.get_vector<std::array<GlobalId, 2>>();
    for (const auto& g : ids) {
      const std::size_t a = index_of(p.id, g[0]), b = index_of(p.id, g[1]);
      if (a == p.size() || b == p.size() || p.is_ghost(b))
        throw Error("distributed: rank " + std::to_string(s) + " computes pair (" +
                    std::to_string(g[0]) + ", " + std::to_string(g[1]) +
                    ") whose particles this rank does not hold");
      e.push_back({static_cast<std::uint32_t>(a), static_cast<std::uint32_t>(b), kRemote | slot++});
    }
    out_recv_counts_[s] = static_cast<int>(ids.size()) * 9;
    out_send_counts_[s] = static_cast<int>(send_outputs_[s].size()) * 9;
  }
  std::sort(e.begin(), e.end(),
            [](const Entry& a, const Entry& b) { return a.i != b.i ? a.i < b.i : a.j < b.j; });
  gather_ = PairList{};
  from_.clear();
  for (const Entry& x : e) {
    gather_.i.push_back(x.i);
    gather_.j.push_back(x.j);
    from_.push_back(x.from);
  }
  index_pairs(p.size(), gather_);
}

bool Exchange::near(const Vec3& x) const {
  const int me = rank();
  if (cuts_.owner(x) == me)
    return true;
  thread_local std::vector<int> others;
  others.clear();
  cuts_.ghost_ranks(x, width_, others);
  return std::binary_search(others.begin(), others.end(), me);
}

std::vector<std::uint32_t> Exchange::near_index(std::span<const Vec3> x,
                                                std::vector<std::size_t>& kept) const {
  std::vector<std::uint32_t> index(x.size(), kNotNear);
  for (std::size_t k = 0; k < x.size(); ++k)
    if (near(x[k])) {
      index[k] = static_cast<std::uint32_t>(kept.size());
      kept.push_back(k);
    }
  return index;
}

void Exchange::keep_near(Simulation& sim) const {
  Particles& p = sim.particles;
  std::vector<std::size_t> kept;
  const std::vector<std::uint32_t> new_index = near_index(p.x, kept);

  NeighborSearch& search = sim.neighbor_search();
  std::vector<Vec3> at_build;
  if (search.positions_at_build().size() == p.size())
    for (std::size_t k : kept)
      at_build.push_back(search.positions_at_build()[k]);

  // The pairs between particles kept, in their order, with their bonds and
  // effect records renumbered in a store of their own (a bond keeps its
  // serial index).
  BondedHertzMindlinLaw* law = bonded_law(sim);
  const PairList& list = sim.pairs();
  const auto out = sim.pair_output();
  PairList pairs;
  std::vector<PairOutput> pair_out;
  std::vector<Bond> bonds;
  std::vector<PairEffectRecord> records;
  for (std::size_t q = 0; q < list.size(); ++q) {
    const std::uint32_t a = new_index[list.i[q]], b = new_index[list.j[q]];
    if (a == kNotNear || b == kNotNear)
      continue;
    PairState st = list.state[q];
    if (st.bond >= 0) {
      bonds.push_back(law->bonds()[static_cast<std::size_t>(st.bond)]);
      st.bond = static_cast<std::int32_t>(bonds.size() - 1);
    }
    if (st.effect >= 0) {
      records.push_back(law->effect_records()[static_cast<std::size_t>(st.effect)]);
      st.effect = static_cast<std::int32_t>(records.size() - 1);
    }
    pairs.i.push_back(a);
    pairs.j.push_back(b);
    pairs.state.push_back(st);
    pair_out.push_back(q < out.size() ? out[q] : PairOutput{});
  }
  if (law) {
    law->bonds() = std::move(bonds);
    law->effect_records() = std::move(records);
  }
  p.reorder(kept);
  index_pairs(p.size(), pairs);
  sim.pairs() = std::move(pairs);
  sim.set_pair_output(std::move(pair_out));
  search.set_positions_at_build(std::move(at_build), search.builds());
  const std::vector<GlobalId>& ids = p.id;
  for (auto& w : sim.boundaries())
    for (BoundaryContacts* c : w->contact_histories()) {
      const Bytes bytes = c->export_selected(
          [&](GlobalId g) { return std::binary_search(ids.begin(), ids.end(), g); });
      c->clear();
      c->import(bytes);
    }
}

} // namespace cemdem::distributed
