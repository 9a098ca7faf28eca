#include "distributed/exchange.h"

#include "base/error.h"
#include "dem/bonded_law.h"
#include "dem/plane_wall.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <functional>
#include <iostream>
#include <numeric>

namespace cemdem::distributed {

namespace {
constexpr int kDoublesPerGhost = 9;  // x, v, w
constexpr int kDoublesPerOutput = 9; // force, torque_i, torque_j
static_assert(sizeof(PairOutput) == kDoublesPerOutput * sizeof(double));

// Runs `communication`, adding its time to `t`; a collective by default.
template <class F>
auto timed(Traffic& t, F&& communication, bool collective = true) {
  const auto start = std::chrono::steady_clock::now();
  struct Stop {
    Traffic& t;
    std::chrono::steady_clock::time_point start;
    bool collective;
    ~Stop() {
      t.seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      if (collective)
        ++t.collectives;
    }
  } stop{t, start, collective};
  return communication();
}

std::uint64_t bytes_of(const std::vector<int>& counts_in_doubles) {
  std::uint64_t n = 0;
  for (int c : counts_in_doubles)
    n += static_cast<std::uint64_t>(c) * sizeof(double);
  return n;
}
} // namespace

double ghost_width(Simulation& sim) {
  double r_max = 0;
  for (double r : sim.particles.radius)
    r_max = std::max(r_max, r);
  return ghost_width(sim, r_max);
}

double ghost_width(Simulation& sim, double r_max) {
  return 2.0 * r_max + 2.0 * sim.neighbor_search().skin();
}

std::unique_ptr<Exchange> cut_space(std::span<const Vec3> x, const Domain& domain,
                                    const SimulationSettings& st, double width) {
  return std::make_unique<Exchange>(Decomposition(x, domain, ranks(), cut_kind(st.decomposition)),
                                    width, st.rebalance_threshold);
}

void Exchange::after_drift(Simulation& sim) {
  Particles& p = sim.particles;
  send_buf_.clear();
  for (const auto& list : send_ghosts_)
    for (std::uint32_t k : list)
      for (const Vec3* a : {&p.x[k], &p.v[k], &p.w[k]})
        send_buf_.insert(send_buf_.end(), {a->x, a->y, a->z});
  std::size_t in = 0;
  for (int c : ghost_recv_counts_)
    in += static_cast<std::size_t>(c);
  recv_buf_.resize(in);
  traffic_.messages += static_cast<std::uint64_t>(timed(
      traffic_,
      [&] {
        return exchange_with_partners(send_buf_, ghost_send_counts_, recv_buf_, ghost_recv_counts_);
      },
      false));
  ++traffic_.steps;
  traffic_.ghost_bytes += bytes_of(ghost_send_counts_);
  std::size_t at = 0;
  for (const auto& list : recv_ghosts_)
    for (std::uint32_t k : list) {
      for (Vec3* a : {&p.x[k], &p.v[k], &p.w[k]}) {
        *a = {recv_buf_[at], recv_buf_[at + 1], recv_buf_[at + 2]};
        at += 3;
      }
    }
}

void Exchange::pair_forces(Simulation& sim, std::vector<PairOutput>& out, EnergyTally& dissipated,
                           double dt) {
  Particles& p = sim.particles;
  PairList& computed = sim.pairs();
  out.resize(computed.size());
  sim.pair_interaction().compute(p, sim.domain, sim.materials, computed, dt, out, dissipated);

  send_buf_.clear();
  for (const auto& list : send_outputs_)
    for (std::uint32_t q : list) {
      const PairOutput& o = out[q];
      for (const Vec3* a : {&o.force, &o.torque_i, &o.torque_j})
        send_buf_.insert(send_buf_.end(), {a->x, a->y, a->z});
    }
  std::size_t in = 0;
  for (int c : out_recv_counts_)
    in += static_cast<std::size_t>(c);
  recv_buf_.resize(in);
  traffic_.messages += static_cast<std::uint64_t>(timed(
      traffic_,
      [&] {
        return exchange_with_partners(send_buf_, out_send_counts_, recv_buf_, out_recv_counts_);
      },
      false));
  traffic_.output_bytes += bytes_of(out_send_counts_);

  received_.resize(in / 9);
  for (std::size_t k = 0; k < received_.size(); ++k) {
    const double* r = recv_buf_.data() + k * 9;
    received_[k] = {{r[0], r[1], r[2]}, {r[3], r[4], r[5]}, {r[6], r[7], r[8]}};
  }
  assign_pair_forces(gather_, from_, kRemote, out, received_, p);
}

void Exchange::check_finite(const Simulation& sim) const {
  std::optional<Instability> here = sim.first_non_finite();
  if (any(here.has_value()))
    throw UnstableEverywhere(std::move(here));
}

void Exchange::rebalance(Simulation& sim) {
  if (ranks() == 1)
    return;
  const auto here = static_cast<std::uint64_t>(owned_);
  const double mean = static_cast<double>(sum(here)) / ranks();
  const double most = max(static_cast<double>(here));
  if (!(most > rebalance_ * mean))
    return;
  const Particles& p = sim.particles;
  std::vector<Vec3> mine;
  mine.reserve(owned_);
  for (std::size_t k = 0; k < p.size(); ++k)
    if (!p.is_ghost(k))
      mine.push_back(p.x[k]);
  Bytes b;
  put_span<Vec3>(b, mine);
  std::vector<Vec3> all;
  for (const Bytes& part : all_gather(b))
    Reader(part).append_to(all);
  cuts_.recut(all);
  ++recuts_;
  if (rank() == 0)
    std::cerr << "cemdem: note: " << to_string(cuts_.kind()) << " cut anew at step "
              << sim.steps_done() << ": a rank owned " << most / mean
              << " x the mean number of particles (rebalance threshold " << rebalance_ << ")\n";
}

bool Exchange::rebuild_due(bool here) {
  return timed(traffic_, [&] { return any(here); });
}

void Exchange::add_traffic(const Traffic& t) {
  traffic_.steps += t.steps;
  traffic_.ghost_bytes += t.ghost_bytes;
  traffic_.output_bytes += t.output_bytes;
  traffic_.boundary_bytes += t.boundary_bytes;
  traffic_.collectives += t.collectives;
  traffic_.messages += t.messages;
  traffic_.seconds += t.seconds;
}

Exchange Exchange::saved() const {
  Exchange e = *this;
  for (auto* v : {&e.send_buf_, &e.recv_buf_})
    std::vector<double>().swap(*v);
  std::vector<PairOutput>().swap(e.received_);
  std::vector<ContactShare>().swap(e.shares_);
  std::vector<std::byte>().swap(e.details_);
  std::vector<std::size_t>().swap(e.order_);
  return e;
}

void Exchange::restore(const Exchange& saved) {
  const Traffic traffic = traffic_;
  const std::size_t recuts = recuts_;
  *this = saved;
  traffic_ = traffic;
  recuts_ = recuts;
}

std::size_t Exchange::ghost_partners() const {
  return static_cast<std::size_t>(std::count_if(
      ghost_send_counts_.begin(), ghost_send_counts_.end(), [](int c) { return c > 0; }));
}

nlohmann::json traffic_report(const Exchange& exchange, const StepTimes& times) {
  struct Row {
    std::uint64_t owned, ghosts, partners;
    Traffic traffic;
    StepTimes times;
  };
  Bytes b;
  put(b, Row{exchange.owned(), exchange.ghosts(), exchange.ghost_partners(), exchange.traffic(),
             times});
  const std::vector<Bytes> parts = gather(b);
  if (rank() != 0)
    return nullptr;
  nlohmann::json rows = nlohmann::json::array();
  for (const Bytes& part : parts) {
    const Row r = Reader(part).get<Row>();
    const Traffic& t = r.traffic;
    const double steps = t.steps > 0 ? static_cast<double>(t.steps) : 1.0;
    rows.push_back({{"owned", r.owned},
                    {"ghosts", r.ghosts},
                    {"ghost_partners", r.partners},
                    {"steps", t.steps},
                    {"ghost_bytes_per_step", static_cast<double>(t.ghost_bytes) / steps},
                    {"output_bytes_per_step", static_cast<double>(t.output_bytes) / steps},
                    {"boundary_bytes_per_step", static_cast<double>(t.boundary_bytes) / steps},
                    {"collectives_per_step", static_cast<double>(t.collectives) / steps},
                    {"messages_per_step", static_cast<double>(t.messages) / steps},
                    {"communication_s_per_step", t.seconds / steps},
                    {"wall_s_per_step", r.times.wall / steps},
                    {"lateral_s_per_step", r.times.lateral / steps},
                    {"sleeve_steps_s_per_step", r.times.sleeve_steps / steps},
                    {"assemblies", r.times.assemblies},
                    {"assembly_s", r.times.assembly}});
  }
  return {{"ranks", ranks()},
          {"decomposition", to_string(exchange.decomposition().kind())},
          {"recuts", exchange.recuts()},
          {"per_rank", rows}};
}

Exchange::BondedPairs Exchange::bonded_pairs_of_owned(Simulation& sim) {
  const int me = rank(), n_ranks = ranks();
  auto* law = dynamic_cast<BondedHertzMindlinLaw*>(&sim.pair_interaction());
  if (!law)
    throw Error("distributed: the pair law '" + sim.pair_interaction().name() +
                "' carries no bonds");
  const PairList& computed = sim.pairs();
  // Per rank, whether each pair whose outputs go there is bonded (0) or not
  // (-1), in the order of those, and the records of the bonded ones.
  std::vector<Bytes> out(n_ranks);
  std::vector<std::int32_t> index;
  std::vector<BondRecord> records;
  for (int d = 0; d < n_ranks; ++d) {
    if (d == me)
      continue;
    index.clear();
    records.clear();
    for (std::uint32_t q : send_outputs_[d]) {
      const std::int32_t b = computed.state[q].bond;
      index.push_back(b < 0 ? -1 : 0);
      if (b >= 0) {
        const Bond& bond = law->bonds()[static_cast<std::size_t>(b)];
        records.push_back({static_cast<std::int32_t>(bond.serial), bond});
      }
    }
    put_span<std::int32_t>(out[d], index);
    put_span<BondRecord>(out[d], records);
  }
  const std::vector<Bytes> in = all_to_all(out);
  const std::size_t store = law->bonds().size();
  BondedPairs result;
  std::vector<std::int32_t> remote; // by slot of the received outputs
  for (int s = 0; s < n_ranks; ++s) {
    if (s == me)
      continue;
    Reader r(in[s]);
    const std::size_t first = remote.size();
    r.append_to(remote);
    // The bonded ones' records, in the same order, past this rank's store.
    const auto got = r.get_vector<BondRecord>();
    result.remote.reserve(result.remote.size() + got.size());
    std::size_t next = 0;
    for (std::size_t k = first; k < remote.size(); ++k)
      if (remote[k] >= 0) {
        if (next == got.size())
          throw Error("distributed: fewer bond records than bonded pairs from rank " +
                      std::to_string(s));
        remote[k] = static_cast<std::int32_t>(store + result.remote.size());
        result.remote.push_back(got[next++].bond);
      }
  }
  PairList& bonded = result.pairs;
  const std::size_t n_bonded = store + result.remote.size(); // an upper bound
  bonded.i.reserve(n_bonded);
  bonded.j.reserve(n_bonded);
  bonded.state.reserve(n_bonded);
  for (std::size_t q = 0; q < gather_.size(); ++q) {
    const std::uint32_t f = from_[q];
    const std::int32_t b = f & kRemote ? remote[f & ~kRemote] : computed.state[f].bond;
    if (b < 0)
      continue;
    bonded.i.push_back(gather_.i[q]);
    bonded.j.push_back(gather_.j[q]);
    bonded.state.emplace_back().bond = b;
  }
  return result;
}

void Exchange::rebuild(Simulation& sim) {
  check_finite(sim);
  rebalance(sim);
  std::vector<PairRecord> kept;
  std::vector<Migrant> owned;
  migrate(sim, kept, owned);
  make_ghosts(sim, std::move(owned));
  make_lists(sim, std::move(kept));
}

void raise_everywhere(const std::string& message) {
  Bytes b;
  if (rank() == 0)
    put_span<char>(b, message);
  const std::vector<char> m = Reader(broadcast(std::move(b))).get_vector<char>();
  if (!m.empty())
    throw ErrorEverywhere(std::string(m.begin(), m.end()));
}

void Exchange::decompose(Simulation& sim) {
  if (ranks() != cuts_.ranks())
    throw Error("distributed: " + std::to_string(cuts_.ranks()) + " boxes for " +
                std::to_string(ranks()) + " ranks");
  const int me = rank();
  Particles& p = sim.particles;
  std::vector<int> dest(p.size());
  std::vector<Migrant> owned;
  for (std::size_t k = 0; k < p.size(); ++k) {
    if (k > 0 && !(p.id[k - 1] < p.id[k]))
      throw Error("distributed: the particles are not in increasing id order");
    // Where the last build left it (wrapped): a position in the box.
    dest[k] = cuts_.owner(sim.domain.any_periodic() ? sim.domain.wrap(p.x[k]) : p.x[k]);
    if (dest[k] == me)
      owned.push_back({p.id[k], p.x[k], p.v[k], p.w[k], p.f[k], p.t[k], p.radius[k], p.mass[k],
                       p.inertia[k], p.material[k], p.fixed[k]});
  }
  // The whole list as it is, not a new one: its pairs, its positions at the
  // build and so the steps of the next rebuilds stay those of the serial run.
  const std::vector<GlobalId> ids = p.id;
  const std::vector<Vec3> at_build = sim.neighbor_search().positions_at_build();
  const auto out = sim.pair_output();
  std::vector<PairRecord> pairs;
  std::vector<PairOutput> pair_out;
  const PairList& list = sim.pairs();
  for (std::size_t q = 0; q < list.size(); ++q)
    if (dest[list.i[q]] == me) {
      pairs.push_back({p.id[list.i[q]], p.id[list.j[q]], list.state[q]});
      pair_out.push_back(q < out.size() ? out[q] : PairOutput{});
    }
  split_walls(sim, [&](GlobalId g) {
    const std::size_t k =
        static_cast<std::size_t>(std::lower_bound(ids.begin(), ids.end(), g) - ids.begin());
    return k < ids.size() && ids[k] == g && dest[k] == me;
  });
  if (me != 0) {
    sim.set_tallies({});
    if (auto* bonded = dynamic_cast<BondedHertzMindlinLaw*>(&sim.pair_interaction())) {
      bonded->set_energy_released(0);
      bonded->take_events(); // a checkpoint's events not yet written: rank 0's
    }
  }
  make_ghosts(sim, std::move(owned));
  take_list(sim, pairs);
  sim.set_pair_output(std::move(pair_out));
  std::vector<Vec3> local_at_build;
  if (at_build.size() == ids.size())
    for (GlobalId g : sim.particles.id)
      local_at_build.push_back(at_build[static_cast<std::size_t>(
          std::lower_bound(ids.begin(), ids.end(), g) - ids.begin())]);
  sim.neighbor_search().set_positions_at_build(std::move(local_at_build),
                                               sim.neighbor_search().builds());
  sim.set_exchange(this);
}

void Exchange::split_walls(Simulation& sim, const std::function<bool(GlobalId)>& mine) {
  std::vector<ContactShare> probe;
  std::vector<std::byte> details;
  for (auto& b : sim.boundaries()) {
    b->contact_shares(sim.particles, probe, details); // refuses a boundary that cannot be split
    b->keep_whole_sums(sim.materials);
    for (BoundaryContacts* c : b->contact_histories()) {
      const Bytes bytes = c->export_selected(mine);
      c->clear();
      c->import(bytes);
    }
  }
}

void Exchange::boundary_sums(Simulation& sim) {
  auto& boundaries = sim.boundaries();
  if (boundaries.empty())
    return;
  // Every boundary's shares and their details in one message: one gather
  // for all of them.
  Bytes out;
  for (auto& b : boundaries) {
    shares_.clear();
    details_.clear();
    b->contact_shares(sim.particles, shares_, details_);
    put_span<ContactShare>(out, shares_);
    put_span<std::byte>(out, details_);
  }
  const std::vector<Bytes> in = timed(traffic_, [&] { return all_gather(out); });
  traffic_.boundary_bytes += out.size();
  std::vector<Reader> readers;
  for (const Bytes& part : in)
    readers.emplace_back(part);
  std::vector<ContactShare> sorted;
  std::vector<std::byte> sorted_details;
  for (auto& b : boundaries) {
    shares_.clear();
    details_.clear();
    for (Reader& r : readers) {
      const auto c = r.get_vector<ContactShare>();
      shares_.insert(shares_.end(), c.begin(), c.end());
      const auto d = r.get_vector<std::byte>();
      details_.insert(details_.end(), d.begin(), d.end());
    }
    const std::size_t size = b->share_detail_size();
    if (details_.size() != shares_.size() * size)
      throw Error("distributed: boundary '" + b->name() + "' sent " +
                  std::to_string(details_.size()) + " bytes of details for " +
                  std::to_string(shares_.size()) + " contact shares");
    // The serial order: by particle id, then the part of the boundary (ring,
    // or the contact's rank among the particle's).
    order_.resize(shares_.size());
    std::iota(order_.begin(), order_.end(), std::size_t{0});
    std::sort(order_.begin(), order_.end(), [&](std::size_t x, std::size_t y) {
      const ContactShare &a = shares_[x], &c = shares_[y];
      return a.id != c.id ? a.id < c.id : a.part < c.part;
    });
    sorted.resize(shares_.size());
    sorted_details.resize(details_.size());
    for (std::size_t q = 0; q < order_.size(); ++q) {
      sorted[q] = shares_[order_[q]];
      std::copy_n(details_.begin() + static_cast<long>(order_[q] * size), size,
                  sorted_details.begin() + static_cast<long>(q * size));
    }
    b->take_shares(sorted, sorted_details);
  }
}

} // namespace cemdem::distributed
