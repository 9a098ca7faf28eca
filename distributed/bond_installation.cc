#include "distributed/bond_installation.h"

#include "base/error.h"
#include "dem/bonded_law.h"
#include "dem/effects/registry.h"
#include "distributed/assemble.h"

#include <algorithm>

namespace cemdem::distributed {

namespace {

// A candidate as it goes to rank 0.
struct Candidate {
  GlobalId a, b;
  CandidateGeometry geo;
};

struct Grain {
  GlobalId id;
  double radius; // [m]
};

// What rank 0 decides for every rank.
struct Decision {
  BondInstallationOptions options;
  std::uint64_t candidates, installed, particles;
  std::uint64_t store;  // bonds in the store before
  double cement_volume; // of the new bonds [m^3]
};

// One of a rank's new bonds: its candidate (index in the rank's list) and
// its index in the serial bond store (Bond::serial).
struct Placement {
  std::uint64_t candidate;
  std::int32_t index;
};

BondedHertzMindlinLaw& bonded_law(Simulation& sim) {
  auto* law = dynamic_cast<BondedHertzMindlinLaw*>(&sim.pair_interaction());
  if (!law)
    throw Error("bond installation: the pair law '" + sim.pair_interaction().name() +
                "' carries no bonds");
  return *law;
}

// This rank's candidates and owned grains, for rank 0.
Bytes pack(const Simulation& local, const std::vector<BondCandidate>& cand) {
  std::vector<Candidate> c;
  c.reserve(cand.size());
  for (const BondCandidate& k : cand)
    c.push_back({k.a, k.b, candidate_geometry(local, k)});
  std::vector<Grain> g;
  const Particles& p = local.particles;
  for (std::size_t k = 0; k < p.size(); ++k)
    if (!p.is_ghost(k))
      g.push_back({p.id[k], p.radius[k]});
  Bytes b;
  put_span<Candidate>(b, c);
  put_span<Grain>(b, g);
  return b;
}

// Rank 0: the serial installation's choices from every rank's candidates
// and grains (`parts`, in rank order); `placements` receives each rank's
// new bonds. `whole`: the assembled state, for the checks on the options;
// `store`: the bonds in the store before [-].
Decision decide(const std::vector<Bytes>& parts, const BondParameters& bp, const Simulation& whole,
                std::size_t store, std::vector<std::vector<Placement>>& placements) {
  struct Entry {
    Candidate c;
    std::uint32_t rank;
    std::uint64_t local;
  };
  std::vector<Entry> cand;
  std::vector<Grain> grains;
  for (std::size_t s = 0; s < parts.size(); ++s) {
    Reader r(parts[s]);
    const auto c = r.get_vector<Candidate>();
    for (std::size_t k = 0; k < c.size(); ++k)
      cand.push_back({c[k], static_cast<std::uint32_t>(s), k});
    const auto g = r.get_vector<Grain>();
    grains.insert(grains.end(), g.begin(), g.end());
  }
  // The serial orders: candidates by ids (each pair is computed on one rank
  // only, so the keys are unique), grains by id.
  std::sort(cand.begin(), cand.end(), [](const Entry& u, const Entry& v) {
    return u.c.a != v.c.a ? u.c.a < v.c.a : u.c.b < v.c.b;
  });
  std::sort(grains.begin(), grains.end(),
            [](const Grain& u, const Grain& v) { return u.id < v.id; });
  std::vector<double> radii(grains.size());
  for (std::size_t k = 0; k < grains.size(); ++k)
    radii[k] = grains[k].radius;
  std::vector<Grain>().swap(grains);

  SpecimenForBonds s;
  s.d50 = median_diameter_by_mass(radii);
  s.coordination = [&] {
    return 2.0 * static_cast<double>(cand.size()) / static_cast<double>(radii.size());
  };
  s.calibrate = [&](double cc) {
    std::vector<CandidateGeometry> geo;
    geo.reserve(cand.size());
    for (const Entry& e : cand)
      geo.push_back(e.c.geo);
    return calibrate_bond_radius(geo, grain_volume(radii), cc, bp.cement);
  };
  Decision d{};
  d.options = resolve_bond_options(bp, s);
  check_installation(whole, d.options);

  const std::vector<std::size_t> chosen =
      chosen_candidates(cand.size(), d.options.fraction, d.options.seed);
  placements.assign(parts.size(), {});
  for (std::size_t k = 0; k < chosen.size(); ++k) {
    const Entry& e = cand[chosen[k]];
    const CandidateGeometry& g = e.c.geo;
    d.cement_volume +=
        bond_cement_volume(bond_radius(d.options, e.c.a, e.c.b, g.ra, g.rb), g.ra, g.rb, g.dist);
    placements[e.rank].push_back({e.local, static_cast<std::int32_t>(store + k)});
  }
  if (store + chosen.size() > static_cast<std::size_t>(INT32_MAX))
    throw Error("too many bonds for PairState.bond");
  d.candidates = cand.size();
  d.installed = chosen.size();
  d.store = store;
  d.particles = radii.size();
  return d;
}

// Rank 0's decision and each rank's placements, on every rank (collective).
Decision receive_decision(const Decision* made, std::vector<std::vector<Placement>>& placements,
                          std::vector<Placement>& mine) {
  std::vector<Bytes> out(static_cast<std::size_t>(ranks()));
  if (made)
    for (std::size_t d = 0; d < out.size(); ++d) {
      put(out[d], *made);
      put_span<Placement>(out[d], placements[d]);
    }
  std::vector<std::vector<Placement>>().swap(placements);
  const std::vector<Bytes> in = all_to_all(out);
  Reader r(in[0]);
  const auto d = r.get<Decision>();
  mine = r.get_vector<Placement>();
  return d;
}

// This rank's bonds of the decision `d`, at the candidates `mine` names,
// into its store. Made, changed by the effects and stored a block at a
// time: the effects change each bond by itself, its site and its place
// (so each rank's bonds come out as in the serial installation), and a
// rank holds one block of new bonds beside its store, not a second store.
void add_placed_bonds(Simulation& local, BondedHertzMindlinLaw& law, const Decision& d,
                      const std::vector<BondCandidate>& cand, const std::vector<Placement>& mine) {
  constexpr std::size_t kBlock = 1 << 16;
  // Local order is id order: the candidate's i is its a (bond_candidates).
  const Particles& p = local.particles;
  PairList& pairs = local.pairs();
  const ActiveEffects* fx = law.effects();
  law.reserve_bonds(mine.size());
  std::vector<Bond> bonds;
  std::vector<BondSite> sites;
  for (std::size_t first = 0; first < mine.size(); first += kBlock) {
    const std::size_t end = std::min(mine.size(), first + kBlock);
    bonds.clear();
    sites.clear();
    for (std::size_t k = first; k < end; ++k) {
      const BondCandidate& c = cand[mine[k].candidate];
      const std::uint32_t i = pairs.i[c.pair], j = pairs.j[c.pair];
      if (p.id[i] != c.a)
        throw Error("distributed: the particles are not in increasing id order");
      const Vec3 x = local.domain.minimum_image(p.x[j] - p.x[i]);
      bonds.push_back(new_bond(d.options, c.a, c.b, p.radius[i], p.radius[j], x));
      // Its place among all new bonds in id order: the serial store index
      // (Placement) less the bonds before.
      sites.push_back({&local.materials.pair(p.material[i], p.material[j]), p.radius[i],
                       p.radius[j], static_cast<std::uint64_t>(mine[k].index) - d.store});
    }
    if (fx && !fx->empty())
      fx->on_bonds_installed(bonds, sites, d.options.seed);
    for (std::size_t k = first; k < end; ++k)
      pairs.state[cand[mine[k].candidate].pair].bond =
          law.add_bond(bonds[k - first], static_cast<std::uint32_t>(mine[k].index));
  }
}

// The stable time step of the whole system with the bonds [s] (collective).
double stable_time_step(Simulation& local, Exchange& exchange, BondedHertzMindlinLaw& law) {
  const Exchange::BondedPairs bonded = exchange.bonded_pairs_of_owned(local);
  const double k =
      max(max_bond_stiffness_per_mass(local.particles, bonded.pairs, law.bonds(), bonded.remote));
  const double rayleigh = -max(-local.rayleigh_time_step());
  return Simulation::stable_time_step(rayleigh, k);
}

} // namespace

CaseBonds install_case_bonds(Simulation& local, Exchange& exchange, Simulation* whole,
                             const BondParameters& bp) {
  BondedHertzMindlinLaw& law = bonded_law(local);
  // The serial store's size: rank 0's whole one (each rank holds its own bonds).
  const std::size_t store = whole ? bonded_law(*whole).bonds().size() : 0;
  // The serial installation rebuilds the list twice (resolve_bond_options,
  // install_bonds) on particles that do not move between: one rebuild here,
  // and the serial build count, which a checkpoint keeps.
  exchange.rebuild(local);
  NeighborSearch& search = local.neighbor_search();
  search.set_positions_at_build(search.positions_at_build(), search.builds() + 1);
  // The last step's outputs are of the old list; the next step makes them anew.
  local.set_pair_output(std::vector<PairOutput>(local.pairs().size()));

  std::vector<BondCandidate> cand = bond_candidates(local, bp.gap_tolerance);
  std::vector<Bytes> parts = gather(pack(local, cand));
  std::vector<std::vector<Placement>> placements;
  Decision made{};
  std::string refused;
  if (whole) {
    try {
      made = decide(parts, bp, *whole, store, placements);
    } catch (const Error& e) {
      refused = e.what();
    }
  }
  std::vector<Bytes>().swap(parts);
  raise_everywhere(refused);
  std::vector<Placement> mine;
  const Decision d = receive_decision(whole ? &made : nullptr, placements, mine);

  add_placed_bonds(local, law, d, cand, mine);
  std::vector<Placement>().swap(mine);
  std::vector<BondCandidate>().swap(cand);
  const double stable = stable_time_step(local, exchange, law);
  limit_time_step_to_bonds(local, stable);

  if (whole)
    bonded_law(*whole).bonds().resize(store + d.installed);
  assemble(local, whole);
  CaseBonds result{d.options, {}};
  if (whole) {
    limit_time_step_to_bonds(*whole, stable);
    BondInstallationReport& r = result.report;
    set_counts(r, d.candidates, d.installed, d.particles);
    r.cement_volume = d.cement_volume;
    r.cement_content = realised_cement_content(*whole, bp.cement);
    r.stable_time_step = stable;
  }
  Bytes b;
  put(b, result.report);
  result.report = Reader(broadcast(std::move(b))).get<BondInstallationReport>();
  return result;
}

} // namespace cemdem::distributed
