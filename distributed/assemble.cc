#include "distributed/assemble.h"

#include "base/error.h"
#include "dem/bonded_law.h"
#include "dem/boundary_contacts.h"
#include "dem/neighbor_search.h"

#include <algorithm>
#include <deque>
#include <functional>
#include <numeric>
#include <queue>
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

// The range of `n` items in chunk `c` of `k`.
std::pair<std::size_t, std::size_t> chunk_range(std::size_t n, std::size_t c, std::size_t k) {
  return {n * c / k, n * (c + 1) / k};
}

// This rank's part: owned particles with their positions at the last build,
// computed pairs and their effect records, the bonds it holds or saw break,
// failure events, walls, tallies. Made in chunks of at most about
// kChunkBytes, each a range of the particles, of the pairs (with their
// records) and of the bonds, the first with the events, tallies and walls
// too: a rank holds one chunk of its part beside its state, not the whole
// part (1.5 kB per bonded grain, the largest consumer at a non-root rank's
// peak: bench/RESULTS.md, session 27).
class PartChunks {
public:
  explicit PartChunks(Simulation& local)
      : local_(local), law_(dynamic_cast<BondedHertzMindlinLaw*>(&local.pair_interaction())) {
    const Particles& p = local.particles;
    owned_.reserve(p.size());
    for (std::size_t k = 0; k < p.size(); ++k)
      if (!p.is_ghost(k))
        owned_.push_back(static_cast<std::uint32_t>(k));
    if (law_) {
      for (const PairState& st : local.pairs().state)
        if (st.bond >= 0)
          bonds_.push_back(st.bond);
      // The bonds that broke here since the last assembly: rank 0 keeps their
      // final state from now on, and this rank's next rebuild drops them
      // (Exchange::keep_own_bonds).
      events_ = law_->take_events();
      for (std::int32_t k : broken_bonds_of(*law_, events_))
        bonds_.push_back(k);
    }
    const StepTallies t = local.tallies();
    tallies_ = {t.dissipated, t.work_gravity, law_ ? law_->energy_released() : 0.0};
    for (auto& w : local.boundaries())
      for (BoundaryContacts* c : w->contact_histories())
        walls_.push_back(c->export_selected([](GlobalId) { return true; }));
    const std::size_t bytes = owned_.size() * (sizeof(Migrant) + sizeof(Vec3)) +
                              local.pairs().size() * sizeof(PairPart) +
                              bonds_.size() * sizeof(BondRecord);
    count_ = std::max<std::size_t>(1, (bytes + kChunkBytes - 1) / kChunkBytes);
  }

  std::size_t count() const { return count_; }

  Bytes chunk(std::size_t c) const {
    const Particles& p = local_.particles;
    const PairList& pairs = local_.pairs();
    const auto [p0, p1] = chunk_range(owned_.size(), c, count_);
    const auto [q0, q1] = chunk_range(pairs.size(), c, count_);
    const auto [b0, b1] = chunk_range(bonds_.size(), c, count_);
    std::vector<std::int32_t> records; // the chunk's pairs' effect records, in pair order
    for (std::size_t q = q0; q < q1; ++q)
      if (pairs.state[q].effect >= 0)
        records.push_back(pairs.state[q].effect);
    const bool first = c == 0;

    constexpr std::size_t count = sizeof(std::uint64_t);
    std::size_t size = 6 * count + (p1 - p0) * (sizeof(Migrant) + sizeof(Vec3)) +
                       (q1 - q0) * sizeof(PairPart) + records.size() * sizeof(PairEffectRecord) +
                       (b1 - b0) * sizeof(BondRecord) + 1;
    if (first) {
      size += events_.size() * sizeof(BondFailureEvent) + sizeof(Tallies);
      for (const Bytes& w : walls_)
        size += count + w.size();
    }
    Bytes b;
    b.reserve(size);
    put_each<Migrant>(b, p1 - p0, [&](std::size_t k) { return migrant(p, owned_[p0 + k]); });
    const std::vector<Vec3>& xb = local_.neighbor_search().positions_at_build();
    put_each<Vec3>(b, p1 - p0, [&](std::size_t k) { return xb[owned_[p0 + k]]; });
    const auto out = local_.pair_output();
    std::int32_t record = 0;
    put_each<PairPart>(b, q1 - q0, [&](std::size_t k) {
      const std::size_t q = q0 + k;
      PairPart x{p.id[pairs.i[q]], p.id[pairs.j[q]], pairs.state[q], out[q]};
      if (x.state.bond >= 0) // the whole state's store is the serial one
        x.state.bond =
            static_cast<std::int32_t>(law_->bonds()[static_cast<std::size_t>(x.state.bond)].serial);
      if (x.state.effect >= 0) // this chunk's records, in pair order
        x.state.effect = record++;
      return x;
    });
    put_each<PairEffectRecord>(b, records.size(), [&](std::size_t k) {
      return law_->effect_records()[static_cast<std::size_t>(records[k])];
    });
    put_each<BondRecord>(b, b1 - b0, [&](std::size_t k) {
      const Bond& bond = law_->bonds()[static_cast<std::size_t>(bonds_[b0 + k])];
      return BondRecord{static_cast<std::int32_t>(bond.serial), bond};
    });
    put(b, static_cast<std::uint8_t>(first));
    if (first) {
      put_span<BondFailureEvent>(b, events_);
      put(b, tallies_);
      for (const Bytes& w : walls_)
        put_span<std::byte>(b, w);
    }
    return b;
  }

private:
  static constexpr std::size_t kChunkBytes = std::size_t{1} << 20;
  Simulation& local_;
  BondedHertzMindlinLaw* law_;
  std::vector<std::uint32_t> owned_;
  std::vector<std::int32_t> bonds_;
  std::vector<BondFailureEvent> events_;
  Tallies tallies_{};
  std::vector<Bytes> walls_;
  std::size_t count_ = 1;
};

std::size_t index_of(const std::vector<GlobalId>& ids, GlobalId g) {
  return static_cast<std::size_t>(std::lower_bound(ids.begin(), ids.end(), g) - ids.begin());
}

// The pairs of one rank's part, in the order its list holds them: by
// (lower id, higher id), since a rank keeps its grains in id order and
// computes the pairs whose lower id it owns. Kept in the chunks they came
// in, so that a merge frees each chunk once it has taken it.
using PairRun = std::deque<std::vector<PairPart>>;

// The ranks' runs merged into the whole list, in (lower id, higher id)
// order as the serial list holds them: rank 0 holds the whole list and
// what is left of the runs, not the runs beside all of the list.
void merge_pairs(std::vector<PairRun> runs, std::size_t n, Simulation& whole) {
  using Key = std::pair<GlobalId, GlobalId>;
  std::vector<std::size_t> at(runs.size(), 0);
  const auto key = [&](std::size_t r) {
    const PairPart& x = runs[r].front()[at[r]];
    return Key{x.a, x.b};
  };
  using Head = std::pair<Key, std::size_t>;
  std::priority_queue<Head, std::vector<Head>, std::greater<>> heads;
  for (std::size_t r = 0; r < runs.size(); ++r)
    if (!runs[r].empty())
      heads.push({key(r), r});
  const std::vector<GlobalId>& ids = whole.particles.id;
  PairList& pairs = whole.pairs();
  pairs.i.reserve(n);
  pairs.j.reserve(n);
  pairs.state.reserve(n);
  std::vector<PairOutput> out;
  out.reserve(n);
  while (!heads.empty()) {
    const auto [k, r] = heads.top();
    heads.pop();
    const PairPart& x = runs[r].front()[at[r]];
    if (x.a >= x.b || (!pairs.i.empty() && Key{ids[pairs.i.back()], ids[pairs.j.back()]} >= k))
      throw Error("distributed: the pairs of a rank's part are not in id order at (" +
                  std::to_string(x.a) + ", " + std::to_string(x.b) + ")");
    pairs.i.push_back(static_cast<std::uint32_t>(index_of(ids, x.a)));
    pairs.j.push_back(static_cast<std::uint32_t>(index_of(ids, x.b)));
    pairs.state.push_back(x.state);
    out.push_back(x.out);
    if (++at[r] == runs[r].front().size()) {
      runs[r].pop_front();
      at[r] = 0;
    }
    if (!runs[r].empty())
      heads.push({key(r), r});
  }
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

  // A chunk of a rank's part (PartChunks), in the order made.
  void add(const Bytes& part) {
    Reader r(part);
    r.append_to(owned_);
    r.append_to(at_build_);
    std::vector<PairPart> pairs = r.get_vector<PairPart>();
    const auto base = static_cast<std::int32_t>(records_.size());
    r.append_to(records_);
    for (PairPart& x : pairs)
      if (x.state.effect >= 0)
        x.state.effect += base;
    for (auto n = r.get<std::uint64_t>(); n > 0; --n) {
      const auto b = r.get<BondRecord>();
      law_->bonds()[static_cast<std::size_t>(b.index)] = b.bond;
    }
    const bool first = r.get<std::uint8_t>() != 0;
    if (first || runs_.empty())
      runs_.emplace_back();
    pair_count_ += pairs.size();
    if (!pairs.empty())
      runs_.back().push_back(std::move(pairs));
    if (!first)
      return; // a later chunk of a rank's part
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
    reserve_attributes(p, order.size());
    std::vector<Vec3> xb;
    xb.reserve(order.size());
    for (std::size_t k : order) {
      append_attributes(p, owned_[k]);
      xb.push_back(at_build_[k]);
    }
    std::vector<Migrant>().swap(owned_);
    std::vector<Vec3>().swap(at_build_);
    merge_pairs(std::move(runs_), pair_count_, whole_);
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
  Simulation& local_;
  Simulation& whole_;
  BondedHertzMindlinLaw* law_;
  std::vector<Migrant> owned_;
  std::vector<Vec3> at_build_;
  std::vector<PairRun> runs_; // each rank's pairs
  std::size_t pair_count_ = 0;
  std::vector<PairEffectRecord> records_;
  std::vector<BondFailureEvent> events_;
  StepTallies sum_;
  double released_ = 0;
};

} // namespace

void assemble(Simulation& local, Simulation* whole) {
  const PartChunks mine(local);
  std::size_t next = 0;
  const auto make = [&] { return mine.chunk(next++); };
  if (!whole) {
    gather_chunks(mine.count(), make, [](Bytes&&) {});
    return;
  }
  Assembly assembly(local, *whole);
  gather_chunks(mine.count(), make, [&](Bytes&& part) {
    const Bytes held = std::move(part); // freed once read
    assembly.add(held);
  });
  assembly.finish();
}

} // namespace cemdem::distributed
