#include "distributed/checkpoint_part.h"

#include "base/error.h"
#include "dem/neighbor_search.h"
#include "dem/selected_rows.h"

#include <algorithm>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

namespace cemdem::distributed {

namespace {

// The tables of the whole state, as Simulation::save names them: arrays with
// one row per particle, pair, bond, pending failure event, effect record.
constexpr const char* kParticles = "simulation/particles/";
constexpr const char* kAtBuild = "simulation/neighbor_search/x_at_build";
constexpr const char* kPairs = "simulation/pairs/";
constexpr const char* kOutputs = "simulation/pair_output/";
constexpr const char* kBonds = "simulation/pair_law/bonds/";
constexpr const char* kEvents = "simulation/pair_law/pending_events/";
constexpr const char* kRecords = "simulation/pair_law/effect_records/";

std::string in(const char* table, const char* name) {
  return std::string(table) + name;
}

template <typename T>
std::size_t rows_of(const StateArchive& a, const char* table, const char* column) {
  const std::string name = in(table, column);
  return a.contains(name) ? a.size_of<T>(name) : 0;
}

// The rows of the part and its pairs' index columns, renumbered.
struct PartRows {
  std::vector<std::size_t> particles, pairs, bonds, records;
  std::vector<std::uint32_t> i, j;
  std::vector<std::int32_t> bond, effect;
};

// Shows `a` as the part `rows` (none of any table when `rows` is empty).
void show(SelectedRows& view, const StateArchive& a, const PartRows& rows) {
  const std::size_t n = rows_of<GlobalId>(a, kParticles, "id");
  const std::size_t m = rows_of<std::uint32_t>(a, kPairs, "i");
  const std::size_t outputs = rows_of<Vec3>(a, kOutputs, "force");
  const std::size_t bonds = rows_of<GlobalId>(a, kBonds, "gid_a");
  if (outputs != m && outputs != 0)
    throw Error(a.description() + ": " + std::to_string(outputs) + " pair outputs for " +
                std::to_string(m) + " pairs");
  view.select(kParticles, n, rows.particles);
  view.select(kAtBuild, n, rows.particles);
  view.select(kPairs, m, rows.pairs);
  view.select(kOutputs, m, rows.pairs);
  view.select(kBonds, bonds, rows.bonds);
  view.select(kEvents, rows_of<std::uint64_t>(a, kEvents, "step"), {});
  view.select(kRecords, rows_of<std::uint8_t>(a, kRecords, "cemented"), rows.records);

  PairList list;
  list.i = rows.i;
  list.j = rows.j;
  index_pairs(rows.particles.size(), list);
  view.replace(in(kPairs, "i"), list.i);
  view.replace(in(kPairs, "j"), list.j);
  view.replace(in(kPairs, "begin"), list.begin);
  view.replace(in(kPairs, "tbegin"), list.tbegin);
  view.replace(in(kPairs, "tpair"), list.tpair);
  view.replace(in(kPairs, "bond"), rows.bond);
  view.replace(in(kPairs, "effect"), rows.effect);
  // A whole store leaves out its bonds' serial indices: their rows.
  if (!a.contains(in(kBonds, "serial")))
    view.replace(in(kBonds, "serial"),
                 std::vector<std::uint32_t>(rows.bonds.begin(), rows.bonds.end()));
}

// The particles at `x` (the whole's positions) that `exchange` keeps here,
// the pairs between them and what those carry.
PartRows rows_near(const StateArchive& a, const Exchange& exchange, std::span<const Vec3> x) {
  PartRows rows;
  const std::vector<std::uint32_t> new_index = exchange.near_index(x, rows.particles);
  const std::size_t pairs = rows_of<std::uint32_t>(a, kPairs, "i");
  const std::size_t bonds = rows_of<GlobalId>(a, kBonds, "gid_a");
  const std::size_t records = rows_of<std::uint8_t>(a, kRecords, "cemented");
  const bool effects = a.contains(in(kPairs, "effect"));
  if (a.size_of<std::uint32_t>(in(kPairs, "j")) != pairs ||
      a.size_of<std::int32_t>(in(kPairs, "bond")) != pairs ||
      (effects && a.size_of<std::int32_t>(in(kPairs, "effect")) != pairs))
    throw Error(a.description() + ": the pair list has arrays of different lengths");
  // Every pair checked, kept or not, so that a bad checkpoint is every
  // rank's error alike.
  const auto check = [&](std::size_t q, std::int32_t k, std::size_t size, const char* what) {
    if (k >= 0 && static_cast<std::size_t>(k) >= size)
      throw Error(a.description() + ": pair " + std::to_string(q) + " has " + what + " " +
                  std::to_string(k) + " of " + std::to_string(size));
  };
  // The index of a carried row in the part's store (-1: none).
  const auto carry = [](std::int32_t k, std::vector<std::size_t>& kept) -> std::int32_t {
    if (k < 0)
      return -1;
    kept.push_back(static_cast<std::size_t>(k));
    return static_cast<std::int32_t>(kept.size() - 1);
  };
  // The index columns in blocks: a rank holds one block of them, not the
  // whole list's.
  for (std::size_t first = 0; first < pairs; first += SelectedRows::kBlock) {
    const std::size_t n = std::min(SelectedRows::kBlock, pairs - first);
    const auto i = a.get_range<std::uint32_t>(in(kPairs, "i"), first, n);
    const auto j = a.get_range<std::uint32_t>(in(kPairs, "j"), first, n);
    const auto bond = a.get_range<std::int32_t>(in(kPairs, "bond"), first, n);
    const auto effect = effects ? a.get_range<std::int32_t>(in(kPairs, "effect"), first, n)
                                : std::vector<std::int32_t>(n, -1);
    for (std::size_t k = 0; k < n; ++k) {
      const std::size_t q = first + k;
      if (i[k] >= new_index.size() || j[k] >= new_index.size())
        throw Error(a.description() + ": pair " + std::to_string(q) + " names a particle beyond " +
                    std::to_string(new_index.size()));
      check(q, bond[k], bonds, "bond");
      check(q, effect[k], records, "effect record");
      const std::uint32_t ni = new_index[i[k]], nj = new_index[j[k]];
      if (ni == Exchange::kNotNear || nj == Exchange::kNotNear)
        continue;
      rows.pairs.push_back(q);
      rows.i.push_back(ni);
      rows.j.push_back(nj);
      rows.bond.push_back(carry(bond[k], rows.bonds));
      rows.effect.push_back(carry(effect[k], rows.records));
    }
  }
  return rows;
}

} // namespace

std::unique_ptr<Exchange> load_part(const StateArchive& a, Simulation& sim,
                                    const SimulationSettings& st) {
  // First nothing of the tables: the checkpoint checked against the case,
  // and the domain and skin that the cut needs.
  {
    SelectedRows view(a);
    show(view, a, PartRows{});
    sim.load(view);
  }
  const std::size_t n = rows_of<double>(a, kParticles, "radius");
  double r_max = 0;
  for (std::size_t first = 0; first < n; first += SelectedRows::kBlock)
    for (double r : a.get_range<double>(in(kParticles, "radius"), first,
                                        std::min(SelectedRows::kBlock, n - first)))
      r_max = std::max(r_max, r);
  std::unique_ptr<Exchange> exchange;
  PartRows rows;
  {
    const auto x = a.get_array<Vec3>(in(kParticles, "position"));
    exchange = cut_space(x, sim.domain, st, ghost_width(sim, r_max));
    rows = rows_near(a, *exchange, x);
  }
  SelectedRows view(a);
  show(view, a, rows);
  sim.load(view);
  return exchange;
}

} // namespace cemdem::distributed
