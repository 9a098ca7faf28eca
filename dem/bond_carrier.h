#pragma once
// What a pair law that carries bonds (cement) shows of them: the store, the
// counts, the failure events and the loading state stamped on them. Outputs,
// probes and the bond installation reach the bonds only through this
// (PairInteraction::bond_carrier()), so that every bond law is seen by all of
// them; BondedHertzMindlinLaw (bonded_law.h) is the one there is.

#include "dem/domain.h"
#include "dem/parallel_bond.h"

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <ostream>
#include <span>
#include <vector>

namespace cemdem {

class ActiveEffects;

struct BondFailureEvent {
  std::size_t step = 0; // step of the force evaluation in which it failed
  double time = 0;      // [s]
  Vec3 position;        // contact point (wrapped into a periodic box) [m]
  BondState mode = BondState::broken_normal;
  double sigma = 0;       // σ at failure, tension positive [Pa]
  double tau = 0;         // τ at failure [Pa]
  double loading = 0;     // the loading state set by the driver (e.g. axial strain)
  double energy = 0;      // elastic energy that left with the bond [J]
  std::uint32_t bond = 0; // index in the store of a serial run (Bond::serial)
  GlobalId gid_a = 0, gid_b = 0;
};

struct BondCounts {
  std::size_t intact = 0;
  std::size_t broken_normal = 0;
  std::size_t broken_shear = 0;
  std::size_t total() const { return intact + broken_normal + broken_shear; }
};

class BondCarrier {
public:
  virtual ~BondCarrier() = default;

  // Every bond with its state, in store order; PairState.bond indexes it.
  virtual const std::vector<Bond>& bonds() const = 0;
  // Appends an intact, stress-free bond and returns its index; the caller
  // sets PairState.bond of the pair to it. Throws Error on a bond the law
  // cannot carry (a non-positive radius, stiffness or strength).
  virtual std::int32_t add_bond(Bond b) = 0;
  // Room for `more` bonds beyond the present ones, so that an installation
  // of n bonds holds n, not up to 2n (the vector's growth).
  virtual void reserve_bonds(std::size_t more) = 0;
  // Index of the bond between these two particles (either order), or -1.
  virtual std::int32_t find_bond(GlobalId a, GlobalId b) const = 0;
  // Intact / broken-normal / broken-shear bonds of the store now.
  virtual BondCounts counts() const = 0;

  // Failure events since the last take_events(), in a thread-independent order.
  virtual const std::vector<BondFailureEvent>& events() const = 0;
  virtual std::vector<BondFailureEvent> take_events() = 0;
  // The loading state stored with each failure event (e.g. axial strain).
  virtual void set_loading_state(double s) = 0;
  virtual double loading_state() const = 0;

  // The active optional effects the installation consults (null: none).
  virtual const ActiveEffects* effects() const = 0;
};

// Implemented in bonded_law.cc, for any law that carries bonds.
// Bond failure events as CSV (DIR/bond_events.csv): one header line, then one
// row per event: step,time,x,y,z,mode,sigma,tau,loading,energy,bond,gid_a,gid_b
// (SI units; mode "normal" or "shear"; full precision).
void write_bond_events_header(std::ostream& out);
void write_bond_event_row(std::ostream& out, const BondFailureEvent& e);
// ParaView: every bond of the store as a line cell from centre a to centre b
// (minimum image in a periodic box), with cell data state (0 intact, 1 broken
// in tension/normal, 2 broken in shear), bond radius [m], Fn [N] (> 0
// compression), |Fs| [N], σ and τ [Pa] (their values at failure for broken
// bonds), and gid_a, gid_b. A VTK XML UnstructuredGrid (.vtu), ASCII, written
// atomically. Bonds whose particles are absent are skipped. `which`: every
// bond of the store, or only its intact or only its broken ones (a
// distributed run's pieces: each rank's intact bonds, and the broken ones of
// the whole state).
enum class BondSelection { all, intact, broken };
void write_bonds_vtu(const std::filesystem::path& path, const Particles& p, const Domain& domain,
                     const BondCarrier& law, BondSelection which = BondSelection::all);
// The .pvtu that lists `pieces` (relative to its directory) of write_bonds_vtu().
void write_bonds_pvtu(const std::filesystem::path& path, const std::vector<std::string>& pieces);

// Writes all `events` to `path` atomically (write, then rename).
void write_bond_events_csv(const std::filesystem::path& path,
                           std::span<const BondFailureEvent> events);

} // namespace cemdem
