#pragma once
// A rank's part of a distributed run: the particles it owns, the ghosts it
// holds of its neighbors' (dem/particles.h), and what goes between them in
// a step (StepExchange, dem/simulation.h).
//
// Canonical order. Every rank keeps its owned and ghost particles together
// in increasing global id, and never re-sorts them, so that local index
// order is global id order. A pair is then oriented and computed exactly as
// a serial run with the particles in id order ('sort interval' 0) computes
// it: by the rank that owns its lower id, which keeps its history. The force
// on a particle is summed over its pairs in the serial order (partners in
// increasing id), the pairs computed on other ranks taken from their
// outputs, which come back every step. So a run gives the same bits on any
// number of ranks, and the same as that serial run.
//
// A step: the ghosts' positions, velocities and spins after the drift (one
// all-to-all), the rebuild decision over all ranks, the pair outputs of the
// pairs whose higher-id particle another rank owns (one all-to-all). At a
// rebuild, every owned particle whose box changed moves to its new owner
// with the history of the pairs it computes (contact, bond record) and of
// its wall contacts; then the ghosts and pair lists are made anew.

#include "dem/bond_carrier.h"
#include "dem/parallel_bond.h"
#include "dem/simulation.h"
#include "distributed/communicator.h"
#include "distributed/decomposition.h"

#include <nlohmann/json_fwd.hpp>

#include <cstdint>
#include <functional>
#include <memory>
#include <span>
#include <string>
#include <vector>

namespace cemdem {
class BondedHertzMindlinLaw;
}

namespace cemdem::distributed {

// One particle as it travels between ranks.
struct Migrant {
  GlobalId id;
  Vec3 x, v, w, f, t;
  double radius, mass, inertia;
  std::uint16_t material;
  std::uint8_t fixed;
};

// Particle k of `p` as a migrant, and a migrant's attributes appended to `p`
// (every attribute but the ghost flag, which the serial form of the state
// leaves empty).
Migrant migrant(const Particles& p, std::size_t k);
void append_attributes(Particles& p, const Migrant& m);
// Room for `n` particles' attributes (all but the ghost flag).
void reserve_attributes(Particles& p, std::size_t n);

// The history of one pair by the global ids of its particles (a < b).
struct PairRecord {
  GlobalId a, b;
  PairState state;
};

// A bond's record, going with the pair that carries it. `index` is its
// serial index (Bond::serial), by which it is known between ranks: a rank's
// bond store holds its own bonds only, and PairState::bond indexes that
// store. A rank's own bonds are those of the pairs it computes and those
// that broke on it since the output last took their failure events.
struct BondRecord {
  std::int32_t index;
  Bond bond;
};

// A pair's effect record (dem/bonded_law.h) goes with the pair too: in a
// message, PairState::effect indexes the message's records, and the
// receiver appends them to its store and renumbers.

// The store indices of the broken bonds in `law`'s store that `events`
// name: bonds that broke on this rank, whose final state is the output's
// until an assembly takes the events.
std::vector<std::int32_t> broken_bonds_of(const BondedHertzMindlinLaw& law,
                                          std::span<const BondFailureEvent> events);

// The ghost layer: the interaction range 2 r_max + skin, and one more skin
// for bonded pairs, which stay in the list beyond it until they break [m].
double ghost_width(Simulation& sim);
// The same for grains that will grow to radius `r_max` before the next
// decomposition (a specimen's generation) [m].
double ghost_width(Simulation& sim, double r_max);

class Exchange;
// The exchange of a run with settings `st` (the decomposition's kind and
// rebalance threshold), its space cut over the ranks at the particles `x`
// in `domain`; `width`: the ghost layer [m].
std::unique_ptr<Exchange> cut_space(std::span<const Vec3> x, const Domain& domain,
                                    const SimulationSettings& st, double width);

// What one rank sent and how long it spent communicating, summed over the
// steps: the measured side of the scaling model (bench/mpi/weak_scaling.py).
struct Traffic {
  std::uint64_t steps = 0;
  std::uint64_t ghost_bytes = 0;    // ghost refresh: x, v, w of each ghost sent [B]
  std::uint64_t output_bytes = 0;   // outputs of pairs whose j another rank owns [B]
  std::uint64_t boundary_bytes = 0; // this rank's boundary contact shares [B]
  std::uint64_t collectives = 0;    // MPI collective calls
  std::uint64_t messages = 0;       // point-to-point messages to partners (ghosts, outputs)
  double seconds = 0;               // in both, waiting for the others included [s]
};

// A non-finite state found at a rebuild, thrown on every rank at the same
// step (collective): `here` is this rank's first such particle, if any.
struct UnstableEverywhere : Error {
  UnstableEverywhere(std::optional<Instability> i)
      : Error(i ? i->message : "unstable: a particle of another rank has a non-finite state"),
        here(std::move(i)) {}
  std::optional<Instability> here;
};

// An error rank 0 met where the other ranks waited for its decision (bad
// bond options, an initial state that is not finite), thrown on every rank
// alike: rank 0 reports it as a serial run would, the others stop without
// a word of their own.
struct ErrorEverywhere : Error {
  using Error::Error;
};
// Collective: rank 0's `message` ("" when it met no error; ignored
// elsewhere) on every rank, thrown there as ErrorEverywhere.
void raise_everywhere(const std::string& message);

class Exchange final : public StepExchange {
public:
  // `ghost_width`: how far beyond its box a rank holds ghosts [m]; at least
  // the interaction range 2 r_max + skin.
  // `rebalance`: the space is cut anew at a rebuild where the largest
  // count of owned particles exceeds this multiple of the mean [-].
  Exchange(Decomposition cuts, double ghost_width, double rebalance)
      : cuts_(std::move(cuts)), width_(ghost_width), rebalance_(rebalance) {}

  // From a state every rank holds whole (set up the same way on every rank,
  // particles in id order; fresh or loaded from a checkpoint): keeps what
  // this rank owns, with its pairs and wall contacts, and makes the ghosts.
  // The pair list and the positions of its build are kept, so the next
  // rebuilds come at the serial run's steps. The cumulative tallies
  // (dissipation, work, released bond energy) stay with rank 0.
  void decompose(Simulation& sim);
  // For that whole state, before decompose(): drops what this rank will
  // neither own nor hold as a ghost, with the pairs, outputs, positions at
  // the build, bonds, effect records and wall contacts of what it drops
  // (local: no message); the bonds and effect records it keeps go in the
  // order of their pairs. decompose() then keeps what it would have kept of
  // the whole. On a part read from a checkpoint (load_part) it drops
  // nothing but the wall contacts of others and puts the stores in order.
  void keep_near(Simulation& sim) const;
  // Whether this rank will own or hold as a ghost a particle at `x`: what
  // keep_near() keeps.
  bool near(const Vec3& x) const;
  // For particles at `x`: the index among those near() keeps of each
  // (kNotNear for the others), and in `kept` theirs among `x`, in order.
  static constexpr std::uint32_t kNotNear = ~std::uint32_t{0};
  std::vector<std::uint32_t> near_index(std::span<const Vec3> x,
                                        std::vector<std::size_t>& kept) const;

  void after_drift(Simulation& sim) override;
  bool rebuild_due(bool here) override;
  void rebuild(Simulation& sim) override;
  void pair_forces(Simulation& sim, std::vector<PairOutput>& out, EnergyTally& dissipated,
                   double dt) override;
  void boundary_sums(Simulation& sim) override;

  // Every bonded pair of an owned particle, ordered by (i, j) as one serial
  // list would hold them: those computed here, and those the rank owning
  // the lower id computes, whose bond records come in (one all-to-all).
  // A pair's bond indexes this rank's store, or `remote` past its end. What
  // a sum over a particle's bonds in the serial order needs (collective).
  struct BondedPairs {
    PairList pairs;
    std::vector<Bond> remote;
  };
  BondedPairs bonded_pairs_of_owned(Simulation& sim);

  std::size_t owned() const { return owned_; }
  std::size_t ghosts() const { return owner_.size() - owned_; }
  const Decomposition& decomposition() const { return cuts_; }
  std::size_t recuts() const { return recuts_; }
  const Traffic& traffic() const { return traffic_; }
  // Counts `t` as this exchange's own (a decomposition that replaces another).
  void add_traffic(const Traffic& t);
  // A copy for a restore point (without the scratch of a step), and the
  // return to it: what was sent and recut in between stays counted.
  Exchange saved() const;
  void restore(const Exchange& saved);
  // Ranks this one sends ghosts to.
  std::size_t ghost_partners() const;

private:
  // New cuts when the owned counts are out of balance (collective).
  void rebalance(Simulation& sim);
  // migration.cc
  void migrate(Simulation& sim, std::vector<PairRecord>& kept, std::vector<Migrant>& staying);
  void make_ghosts(Simulation& sim, std::vector<Migrant> owned);
  // A new list from the neighbor search, with the history of `kept`.
  void make_lists(Simulation& sim, std::vector<PairRecord> kept);
  // The list of `pairs` as they are (ordered by ids, every partner here).
  void take_list(Simulation& sim, const std::vector<PairRecord>& pairs);
  // Keeps the wall contacts of the particles `mine` picks; the reactions
  // and work stay with rank 0.
  void split_walls(Simulation& sim, const std::function<bool(GlobalId)>& mine);
  void exchange_remote_pairs(Simulation& sim);
  // Drops from the bond store every bond that is not this rank's own
  // (BondRecord) and renumbers PairState::bond: after each new list.
  void keep_own_bonds(Simulation& sim);
  void check_finite(const Simulation& sim) const;

  Decomposition cuts_;
  double width_;     // [m]
  double rebalance_; // [-]
  std::size_t recuts_ = 0;
  std::size_t owned_ = 0;
  std::vector<int> owner_; // rank owning each local particle
  // Ghost refresh: the owned particles sent to each rank, the ghosts that
  // each rank's values land in, in message order.
  std::vector<std::vector<std::uint32_t>> send_ghosts_, recv_ghosts_;
  std::vector<int> ghost_send_counts_, ghost_recv_counts_; // in doubles
  // Pair outputs: the computed pairs whose j each rank owns, in list order.
  std::vector<std::vector<std::uint32_t>> send_outputs_;
  std::vector<int> out_send_counts_, out_recv_counts_; // in doubles
  // Every pair of an owned particle, computed here or not, for the gather:
  // from_[q] is its index in the computed list, or kRemote | its slot in
  // the received outputs.
  PairList gather_;
  std::vector<std::uint32_t> from_;
  std::vector<PairOutput> received_; // the outputs of the pairs computed elsewhere
  std::vector<double> send_buf_, recv_buf_;
  // Scratch of boundary_sums.
  std::vector<ContactShare> shares_;
  std::vector<std::byte> details_;
  std::vector<std::size_t> order_;
  Traffic traffic_;
};

// One rank's wall time of the steps [s], and of that the time in the
// lateral boundary of a triaxial cell (its contacts and its own motion) and
// in the FE sleeve's own steps, which every rank makes whole (0 without them).
struct StepTimes {
  double wall = 0, lateral = 0, sleeve_steps = 0;
  // Rank 0's whole state assembled from the parts (distributed/assemble.h):
  // how often, and this rank's time in it, waiting included [s].
  std::uint64_t assemblies = 0;
  double assembly = 0;
};

// Every rank's owned and ghost counts, partners, Traffic and StepTimes as
// JSON, on rank 0 (null elsewhere; collective).
nlohmann::json traffic_report(const Exchange& exchange, const StepTimes& times);

inline constexpr std::uint32_t kRemote = 0x80000000u;

} // namespace cemdem::distributed
