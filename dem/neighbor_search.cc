#include "dem/neighbor_search.h"
#include "dem/parallel.h"

#include "base/error.h"

#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <limits>
#include <numeric>

namespace cemdem {

namespace {

constexpr std::uint32_t kNone = std::numeric_limits<std::uint32_t>::max();
constexpr std::size_t kChunk = 512;

struct Grid {
  Vec3 lo;
  std::array<double, 3> inv_size{};
  std::array<long, 3> n{1, 1, 1};
  std::array<bool, 3> periodic{};

  std::size_t cells() const { return static_cast<std::size_t>(n[0] * n[1] * n[2]); }

  std::array<long, 3> coords(const Vec3& x) const {
    std::array<long, 3> c{};
    for (int k = 0; k < 3; ++k) {
      long ck = static_cast<long>(std::floor((x[k] - lo[k]) * inv_size[k]));
      c[k] = std::clamp(ck, 0L, n[k] - 1);
    }
    return c;
  }
  std::size_t index(long cx, long cy, long cz) const {
    return static_cast<std::size_t>((cz * n[1] + cy) * n[0] + cx);
  }

  // The distinct cells around (and including) cell c.
  int stencil(const std::array<long, 3>& c, std::array<std::size_t, 27>& out) const {
    std::array<std::array<long, 3>, 3> opts{};
    std::array<int, 3> nopts{};
    for (int k = 0; k < 3; ++k) {
      nopts[k] = 0;
      for (long d = -1; d <= 1; ++d) {
        long ck = c[k] + d;
        if (periodic[k])
          ck = (ck + n[k]) % n[k];
        else if (ck < 0 || ck >= n[k])
          continue;
        bool seen = false;
        for (int q = 0; q < nopts[k]; ++q)
          seen = seen || opts[k][q] == ck;
        if (!seen)
          opts[k][nopts[k]++] = ck;
      }
    }
    int m = 0;
    for (int a = 0; a < nopts[2]; ++a)
      for (int b = 0; b < nopts[1]; ++b)
        for (int e = 0; e < nopts[0]; ++e)
          out[m++] = index(opts[0][e], opts[1][b], opts[2][a]);
    return m;
  }
};

Grid make_grid(const Particles& p, const Domain& domain, double cutoff) {
  Grid g;
  Vec3 lo, hi;
  for (int k = 0; k < 3; ++k) {
    g.periodic[k] = domain.periodic[k];
    if (domain.periodic[k]) {
      lo[k] = domain.lo[k];
      hi[k] = domain.hi[k];
      if (hi[k] - lo[k] < 2.0 * cutoff)
        throw Error("periodic box edge " + std::to_string(hi[k] - lo[k]) +
                    " m is shorter than twice the interaction range " + std::to_string(cutoff) +
                    " m (2 x largest radius + skin) in direction " + "xyz"[k]);
    } else {
      lo[k] = std::numeric_limits<double>::max();
      hi[k] = std::numeric_limits<double>::lowest();
      for (const Vec3& x : p.x) {
        lo[k] = std::min(lo[k], x[k]);
        hi[k] = std::max(hi[k], x[k]);
      }
    }
  }
  // At most about one cell per particle, so that particles thrown far away do
  // not blow up the grid.
  double size = cutoff;
  const double max_cells = std::max<double>(27.0, 2.0 * static_cast<double>(p.size()));
  for (;;) {
    double cells = 1;
    for (int k = 0; k < 3; ++k)
      cells *= std::max(1.0, std::floor((hi[k] - lo[k]) / size));
    if (cells <= max_cells)
      break;
    size *= 1.26;
  }
  g.lo = lo;
  for (int k = 0; k < 3; ++k) {
    const double len = hi[k] - lo[k];
    g.n[k] = std::max(1L, static_cast<long>(std::floor(len / size)));
    // In periodic directions the cells tile the box exactly; elsewhere the last
    // cell absorbs the remainder.
    g.inv_size[k] = len > 0 ? static_cast<double>(g.n[k]) / len : 0.0;
  }
  return g;
}

struct OldPair {
  std::uint32_t a, b;
  PairState state;
};

// Pair history by global ids: what survives a reorder of the particles.
using KeptHistory = std::vector<std::pair<std::array<GlobalId, 2>, PairState>>;

KeptHistory history_by_ids(const Particles& p, const PairList& pairs) {
  KeptHistory kept;
  kept.reserve(pairs.size());
  for (std::size_t q = 0; q < pairs.size(); ++q)
    if (pairs.state[q].carries_history())
      kept.push_back({{p.id[pairs.i[q]], p.id[pairs.j[q]]}, pairs.state[q]});
  return kept;
}

std::vector<std::size_t> cell_of_particles(const Grid& grid, const Particles& p) {
  std::vector<std::size_t> cell_of(p.size());
  for (std::size_t k = 0; k < p.size(); ++k) {
    const auto c = grid.coords(p.x[k]);
    cell_of[k] = grid.index(c[0], c[1], c[2]);
  }
  return cell_of;
}

// The particles of cell c are members[start[c]] .. members[start[c + 1] - 1],
// in index order.
struct CellLists {
  std::vector<std::uint32_t> start, members;
};

CellLists cell_lists(const Grid& grid, const std::vector<std::size_t>& cell_of) {
  const std::size_t n = cell_of.size();
  CellLists cl{std::vector<std::uint32_t>(grid.cells() + 1, 0), std::vector<std::uint32_t>(n)};
  for (std::size_t k = 0; k < n; ++k)
    ++cl.start[cell_of[k] + 1];
  std::partial_sum(cl.start.begin(), cl.start.end(), cl.start.begin());
  std::vector<std::uint32_t> fill(cl.start.begin(), cl.start.end() - 1);
  for (std::size_t k = 0; k < n; ++k)
    cl.members[fill[cell_of[k]]++] = static_cast<std::uint32_t>(k);
  return cl;
}

// The old history in the new local indices, oriented a < b and sorted; the
// pairs of particle a are pairs[begin[a]] .. pairs[begin[a + 1] - 1].
struct LocalHistory {
  std::vector<OldPair> pairs;
  std::vector<std::uint32_t> begin;
};

// The index of each of `ids` by its value (kNone: not among them): a table by
// id when the largest id is under 8 times their number (a serial run), else
// the ids sorted with their indices (a rank of a large distributed run
// holds a few of them, and a table by id would cost it 4 B per grain of
// the whole specimen at every build).
class LocalIndex {
public:
  explicit LocalIndex(const std::vector<GlobalId>& ids) {
    if (ids.empty())
      return;
    const GlobalId max_gid = *std::max_element(ids.begin(), ids.end());
    if (max_gid / 8 < ids.size()) {
      table_.assign(max_gid + 1, kNone);
      for (std::size_t k = 0; k < ids.size(); ++k)
        table_[ids[k]] = static_cast<std::uint32_t>(k);
      return;
    }
    sorted_.reserve(ids.size());
    for (std::size_t k = 0; k < ids.size(); ++k)
      sorted_.push_back({ids[k], static_cast<std::uint32_t>(k)});
    std::sort(sorted_.begin(), sorted_.end());
  }

  std::uint32_t operator()(GlobalId g) const {
    if (!table_.empty())
      return g < table_.size() ? table_[g] : kNone;
    const auto it =
        std::lower_bound(sorted_.begin(), sorted_.end(), std::pair<GlobalId, std::uint32_t>{g, 0});
    return it != sorted_.end() && it->first == g ? it->second : kNone;
  }

private:
  std::vector<std::uint32_t> table_;
  std::vector<std::pair<GlobalId, std::uint32_t>> sorted_;
};

LocalHistory history_in_local_indices(const Particles& p, KeptHistory kept) {
  const std::size_t n = p.size();
  const LocalIndex index_of(p.id);
  LocalHistory h;
  std::vector<OldPair>& old = h.pairs;
  old.reserve(kept.size());
  for (auto& [g, s] : kept) {
    std::uint32_t a = index_of(g[0]), b = index_of(g[1]);
    if (a == kNone || b == kNone)
      continue;
    if (a > b) {
      std::swap(a, b);
      s.shear.fs = -s.shear.fs;
      s.shear.n = -s.shear.n;
    }
    old.push_back({a, b, s});
  }
  std::sort(old.begin(), old.end(),
            [](const OldPair& u, const OldPair& v) { return u.a != v.a ? u.a < v.a : u.b < v.b; });
  h.begin.assign(n + 1, 0);
  for (const OldPair& o : old)
    ++h.begin[o.a + 1];
  std::partial_sum(h.begin.begin(), h.begin.end(), h.begin.begin());
  return h;
}

// The new pairs, chunk by chunk of particles i: partners j > i and their
// history; the chunks concatenated in order are the pair list.
struct Candidates {
  std::vector<std::vector<std::uint32_t>> j;
  std::vector<std::vector<PairState>> state;
  std::vector<std::uint32_t> count; // pairs of each particle i
};

// Appends the partners of particle i (sorted) and their history to js and st;
// returns how many.
std::uint32_t add_partners(std::size_t i, const Particles& p, const Domain& domain,
                           const Grid& grid, const CellLists& cl, const LocalHistory& h,
                           double skin, std::vector<std::uint32_t>& mine,
                           std::vector<std::uint32_t>& js, std::vector<PairState>& st) {
  std::array<std::size_t, 27> cells{};
  mine.clear();
  const Vec3 xi = p.x[i];
  const double ri = p.radius[i];
  const int m = grid.stencil(grid.coords(xi), cells);
  for (int s = 0; s < m; ++s) {
    for (std::uint32_t q = cl.start[cells[s]]; q < cl.start[cells[s] + 1]; ++q) {
      const std::uint32_t jj = cl.members[q];
      if (jj <= i)
        continue;
      const Vec3 d = domain.minimum_image(p.x[jj] - xi);
      const double rc = ri + p.radius[jj] + skin;
      if (norm2(d) < rc * rc)
        mine.push_back(jj);
    }
  }
  const std::vector<OldPair>& old = h.pairs;
  // Bonded pairs stay whatever their separation.
  for (std::uint32_t q = h.begin[i]; q < h.begin[i + 1]; ++q)
    if (old[q].state.bond >= 0)
      mine.push_back(old[q].b);
  std::sort(mine.begin(), mine.end());
  mine.erase(std::unique(mine.begin(), mine.end()), mine.end());
  // Merge with the old history of this particle (both sorted by partner).
  std::uint32_t q = h.begin[i];
  for (std::uint32_t jj : mine) {
    while (q < h.begin[i + 1] && old[q].b < jj)
      ++q;
    st.push_back(q < h.begin[i + 1] && old[q].b == jj ? old[q].state : PairState{});
    js.push_back(jj);
  }
  return static_cast<std::uint32_t>(mine.size());
}

Candidates find_candidates(const Particles& p, const Domain& domain, const Grid& grid,
                           const CellLists& cl, const LocalHistory& h, double skin) {
  const std::size_t n = p.size();
  const std::size_t nchunks = (n + kChunk - 1) / kChunk;
  Candidates out{std::vector<std::vector<std::uint32_t>>(nchunks),
                 std::vector<std::vector<PairState>>(nchunks), std::vector<std::uint32_t>(n, 0)};
#pragma omp parallel for schedule(dynamic, 1) if (nchunks >= parallel_min_chunks)
  for (std::size_t c = 0; c < nchunks; ++c) {
    std::vector<std::uint32_t> mine;
    const std::size_t end = std::min(n, (c + 1) * kChunk);
    for (std::size_t i = c * kChunk; i < end; ++i)
      out.count[i] = add_partners(i, p, domain, grid, cl, h, skin, mine, out.j[c], out.state[c]);
  }
  return out;
}

// Lays the chunks out as the flat list i, j, state with begin[].
void fill_pair_list(const Candidates& cand, PairList& pairs) {
  const std::size_t n = cand.count.size();
  const std::size_t nchunks = cand.j.size();
  pairs.begin.assign(n + 1, 0);
  for (std::size_t k = 0; k < n; ++k)
    pairs.begin[k + 1] = pairs.begin[k] + cand.count[k];
  const std::size_t np = pairs.begin[n];
  pairs.i.resize(np);
  pairs.j.resize(np);
  pairs.state.resize(np);
  std::vector<std::size_t> chunk_offset(nchunks + 1, 0);
  for (std::size_t c = 0; c < nchunks; ++c)
    chunk_offset[c + 1] = chunk_offset[c] + cand.j[c].size();
#pragma omp parallel for schedule(static) if (nchunks >= parallel_min_chunks)
  for (std::size_t c = 0; c < nchunks; ++c) {
    std::copy(cand.j[c].begin(), cand.j[c].end(), pairs.j.begin() + chunk_offset[c]);
    std::copy(cand.state[c].begin(), cand.state[c].end(), pairs.state.begin() + chunk_offset[c]);
  }
  for (std::size_t k = 0; k < n; ++k)
    std::fill(pairs.i.begin() + pairs.begin[k], pairs.i.begin() + pairs.begin[k + 1],
              static_cast<std::uint32_t>(k));
}

// The pairs of each particle as j, in pair order.
void transpose_pairs(std::size_t n, PairList& pairs) {
  const std::size_t np = pairs.j.size();
  pairs.tbegin.assign(n + 1, 0);
  for (std::size_t q = 0; q < np; ++q)
    ++pairs.tbegin[pairs.j[q] + 1];
  std::partial_sum(pairs.tbegin.begin(), pairs.tbegin.end(), pairs.tbegin.begin());
  pairs.tpair.resize(np);
  std::vector<std::uint32_t> fill(pairs.tbegin.begin(), pairs.tbegin.end() - 1);
  for (std::size_t q = 0; q < np; ++q)
    pairs.tpair[fill[pairs.j[q]]++] = static_cast<std::uint32_t>(q);
}

} // namespace

namespace {

// The largest distance of a particle from its position at the last build, or
// infinity when the particles are not those of the build (or one is not a
// number). A maximum is exact in any order: the same on any number of threads.
double largest_displacement(const Particles& p, const std::vector<Vec3>& x_at_build) {
  if (x_at_build.size() != p.size())
    return std::numeric_limits<double>::infinity();
  const std::size_t n = p.size();
  double d2 = 0;
  int nan = 0;
#pragma omp parallel for reduction(max                                                             \
                                   : d2) reduction(|                                               \
                                                   : nan)                                          \
    schedule(static) if (n >= parallel_min_items)
  for (std::size_t k = 0; k < n; ++k) {
    const double m = norm2(p.x[k] - x_at_build[k]);
    d2 = std::max(d2, m);
    nan |= m != m;
  }
  return nan ? std::numeric_limits<double>::infinity() : std::sqrt(d2);
}

} // namespace

bool NeighborSearch::needs_rebuild(const Particles& p) {
  displacement_ = largest_displacement(p, x_at_build_);
  // Written so that a NaN position also triggers a rebuild (and its check).
  return forced_ || !(displacement_ + (grown_ - grown_at_build_) <= 0.5 * skin_);
}

void NeighborSearch::sort_particles(Particles& p, const std::vector<std::size_t>& cell_of) {
  std::vector<std::size_t> order(p.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return cell_of[a] < cell_of[b]; });
  p.reorder(order);
}

void NeighborSearch::sort_particles_by_id(Particles& p) {
  std::vector<std::size_t> order(p.size());
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(),
            [&](std::size_t a, std::size_t b) { return p.id[a] < p.id[b]; });
  p.reorder(order);
}

bool NeighborSearch::build(Particles& p, const Domain& domain, PairList& pairs) {
  const std::size_t n = p.size();
  if (n > std::numeric_limits<std::uint32_t>::max() - 1)
    throw Error("more particles than the pair list can index");

  // How far the particles came since the last build, before anything moves;
  // measured here, not taken from needs_rebuild(): set-up code builds
  // without asking it first (once per build, against a build's cost).
  const double came = largest_displacement(p, x_at_build_);
  KeptHistory kept = history_by_ids(p, pairs);
  // The old list is the kept history now: freed before the new one is made,
  // so that a build holds one list beside its candidates, not two.
  pairs = PairList{};

  if (domain.any_periodic())
    for (Vec3& x : p.x)
      x = domain.wrap(x);

  double rmax = 0;
  for (double r : p.radius)
    rmax = std::max(rmax, r);
  const double cutoff = 2.0 * rmax + skin_;
  const Grid grid = make_grid(p, domain, cutoff);

  std::vector<std::size_t> cell_of = cell_of_particles(grid, p);
  bool reordered = false;
  if (by_id_) {
    sort_particles_by_id(p);
    cell_of = cell_of_particles(grid, p);
    reordered = true;
    by_id_ = false;
  } else if (sort_every_ > 0 && builds_ % static_cast<std::size_t>(sort_every_) == 0 && n > 1) {
    sort_particles(p, cell_of);
    cell_of = cell_of_particles(grid, p);
    reordered = true;
  }
  ++builds_;

  const CellLists cells = cell_lists(grid, cell_of);
  Candidates candidates = [&] {
    const LocalHistory history = history_in_local_indices(p, std::move(kept));
    return find_candidates(p, domain, grid, cells, history, skin_);
  }();
  fill_pair_list(candidates, pairs);
  candidates = Candidates{};
  transpose_pairs(n, pairs);

  pairs.set_touching_unknown();
  x_at_build_ = p.x;
  // A new epoch of drift() when the particles changed their order or number,
  // or the periodic box may have wrapped some (a jump of a box length).
  if (reordered || !std::isfinite(came) || domain.any_periodic())
    new_epoch();
  else
    travelled_ += came;
  displacement_ = 0;
  grown_at_build_ = grown_;
  forced_ = false;
  return reordered;
}

void NeighborSearch::save(StateArchive& a) const {
  ArchiveScope s(a, "neighbor_search");
  a.put_scalar("skin", skin_, "m");
  a.put_scalar("sort_interval", static_cast<std::int32_t>(sort_every_));
  a.put_scalar("builds", builds_);
  a.put("x_at_build", x_at_build_, "m");
  a.put_scalar("forced", static_cast<std::int32_t>(forced_));
  a.put_scalar("grown_since_build", grown_ - grown_at_build_, "m");
}

void NeighborSearch::new_epoch() {
  // Unique in the process: a boundary's list from before a load (or from
  // another simulation) never matches the epoch of this state.
  static std::atomic<std::uint64_t> last{0};
  epoch_ = ++last;
  // grown_ counts from the epoch; the growth since the build stays what it was.
  grown_at_build_ -= grown_;
  travelled_ = grown_ = 0;
}

void NeighborSearch::load(const StateArchive& a) {
  ArchiveScope s(a, "neighbor_search");
  skin_ = a.get_scalar<double>("skin");
  sort_every_ = a.get_scalar<std::int32_t>("sort_interval");
  builds_ = a.get_scalar<std::size_t>("builds");
  x_at_build_ = a.get_array<Vec3>("x_at_build");
  // Checkpoints from before the flag saved an invalidated list as no positions.
  forced_ = a.contains("forced") && a.get_scalar<std::int32_t>("forced") != 0;
  // The drift starts anew: the boundaries rebuild their lists (which changes
  // no result, only what they look at).
  new_epoch();
  grown_at_build_ =
      a.contains("grown_since_build") ? -a.get_scalar<double>("grown_since_build") : 0.0;
  // Unknown until needs_rebuild() measures it against the loaded positions.
  displacement_ = std::numeric_limits<double>::infinity();
}

void index_pairs(std::size_t n, PairList& pairs) {
  pairs.begin.assign(n + 1, 0);
  for (std::uint32_t i : pairs.i)
    ++pairs.begin[i + 1];
  std::partial_sum(pairs.begin.begin(), pairs.begin.end(), pairs.begin.begin());
  transpose_pairs(n, pairs);
  pairs.set_touching_unknown();
}

void save_pair_list(StateArchive& a, const PairList& pairs) {
  ArchiveScope s(a, "pairs");
  const std::size_t n = pairs.size();
  std::vector<Vec3> fs(n), sn(n);
  std::vector<double> ks(n);
  std::vector<std::int32_t> bond(n), effect(n);
  for (std::size_t q = 0; q < n; ++q) {
    fs[q] = pairs.state[q].shear.fs;
    sn[q] = pairs.state[q].shear.n;
    ks[q] = pairs.state[q].shear.ks;
    bond[q] = pairs.state[q].bond;
    effect[q] = pairs.state[q].effect;
  }
  a.put("i", pairs.i);
  a.put("j", pairs.j);
  a.put("begin", pairs.begin);
  a.put("tbegin", pairs.tbegin);
  a.put("tpair", pairs.tpair);
  a.put("shear_force", fs, "N");
  a.put("shear_normal", sn, "1");
  a.put("shear_stiffness", ks, "N/m");
  a.put("bond", bond);
  a.put("effect", effect);
}

void load_pair_list(const StateArchive& a, PairList& pairs) {
  ArchiveScope s(a, "pairs");
  pairs.i = a.get_array<std::uint32_t>("i");
  pairs.j = a.get_array<std::uint32_t>("j");
  pairs.begin = a.get_array<std::uint32_t>("begin");
  pairs.tbegin = a.get_array<std::uint32_t>("tbegin");
  pairs.tpair = a.get_array<std::uint32_t>("tpair");
  const auto fs = a.get_array<Vec3>("shear_force");
  const auto sn = a.get_array<Vec3>("shear_normal");
  const auto ks = a.get_array<double>("shear_stiffness");
  const auto bond = a.get_array<std::int32_t>("bond");
  const std::size_t n = pairs.i.size();
  // Checkpoints from before the optional effects have no records: none.
  const auto effect =
      a.contains("effect") ? a.get_array<std::int32_t>("effect") : std::vector<std::int32_t>(n, -1);
  if (pairs.j.size() != n || pairs.tpair.size() != n || fs.size() != n || sn.size() != n ||
      ks.size() != n || bond.size() != n || effect.size() != n ||
      pairs.begin.size() != pairs.tbegin.size())
    throw Error(a.description() + ": the pair list has arrays of different lengths");
  pairs.state.resize(n);
  for (std::size_t q = 0; q < n; ++q)
    pairs.state[q] = PairState{{fs[q], sn[q], ks[q]}, bond[q], effect[q]};
  pairs.set_touching_unknown();
}

std::vector<std::pair<GlobalId, GlobalId>> brute_force_pairs(const Particles& p,
                                                             const Domain& domain, double skin) {
  std::vector<std::pair<GlobalId, GlobalId>> out;
  for (std::size_t a = 0; a < p.size(); ++a)
    for (std::size_t b = a + 1; b < p.size(); ++b) {
      const Vec3 d = domain.minimum_image(p.x[b] - p.x[a]);
      const double rc = p.radius[a] + p.radius[b] + skin;
      if (norm2(d) < rc * rc)
        out.emplace_back(std::min(p.id[a], p.id[b]), std::max(p.id[a], p.id[b]));
    }
  std::sort(out.begin(), out.end());
  return out;
}

} // namespace cemdem
