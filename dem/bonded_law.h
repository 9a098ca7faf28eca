#pragma once
// Hertz–Mindlin spheres with parallel bonds (cement) in parallel: the pair law
// of cemented specimens.
//
// Per pair and step:
//  - where the spheres overlap, the Hertz–Mindlin contact (hertz_mindlin.h)
//    acts, bonded or not. While the bond is intact the contact is held in stick
//    (slip_allowed = false; reference paper §3: "no slip is possible at the
//    contact while the bond remains intact"). Keeping the contact active under
//    the bond is what Potyondy & Cundall (2004) and PFC do; note that it adds
//    the Hertz stiffness to the bond's and so sets part of the small-strain
//    stiffness of a cemented specimen;
//  - where a bond exists and is intact, the parallel bond (parallel_bond.h)
//    acts as well, whatever the gap: a bonded pair stays in the pair list.
//    The bond force and moment are added to the contact force; the moments act
//    as pure couples (a gets -M, b gets +M), and each sphere gets the torque of
//    the bond force about its centre (branch × force), the branch ending at
//    the contact point x_a + (R_a + gap/2) n.
//  - the failure check runs in the same kernel. A failed bond stops acting in
//    that very step; the pair becomes an unbonded contact (slip allowed) and
//    its PairState.bond is reset to -1, so that it may leave the pair list once
//    the spheres separate. The bond record stays in the store with its failure
//    mode and its last force and moment.
//
// Bonds live in the store of the law (`bonds()`); PairState.bond indexes it.
// Each bond belongs to exactly one pair and each pair is computed by one
// thread, so the kernel writes bonds without races. The pair list orders a
// pair by local index (i < j), which changes when particles are re-sorted; the
// bond keeps its own orientation by global ids (gid_a -> gid_b), and the kernel
// compares p.id[i] with gid_a to apply the bond's force with the right sign.
//
// Speed: the pairs without a bond are computed by the unbonded law's
// vectorised kernel (HertzMindlinLaw::compute_subset), the bonded pairs by this
// law's (bond_lanes.h), on the same instruction set and threads; both work in
// place on index lists. Each lane of the bond kernel does the operations of the
// scalar kernel (bonded_law_kernel.inc, which serves the pairs the optional
// effects claim) in its order, so the two give the same bits.
//
// Failure events are collected per thread with the index of their pair and
// sorted by it after the loop (the order of the pair list, i.e. of the chunks),
// so the event list is the same for any number of threads.
//
// Clock. The law counts its force evaluations: Simulation::initialise computes
// the forces of step 0 at time 0, each Simulation::step those of the next step
// at t += dt; events carry that step and time. A driver that computes forces
// in another pattern sets them with set_clock(). Like the contact law, every
// evaluation advances the history by v dt, Simulation::initialise's included:
// bonds present at initialise should have the velocities of that state's
// half step (normally zero, as after installation at rest or from a packing).
//
// Energy. Bond strain energy is part of strain_energy(). The elastic energy a
// bond holds when it breaks leaves the system: its energy at the start of the
// step it broke in, plus half the work the grains did on it in that step
// (velocity Verlet applies half of the step's last force); summed in
// energy_released(), which the simulation's energy balance books beside the
// dissipation.
//
// Optional effects (dem/effects/). With set_effects() and an effect that
// claims pairs (PairScope), the claimed pairs (cemented ones, or all) run the
// scalar kernel with the effects' hooks: the contact's friction and an added
// moment. Their history beyond PairState lives in the law's store of
// PairEffectRecord, indexed by PairState.effect like the bond store by
// PairState.bond: whether the pair carried a bond (set when it breaks) and the
// moment's history, kept in the pair's frame by global id, so that it needs no
// flip when the list reorders the pair. The neighbor search carries the index
// with the state; a pair that leaves the list leaves its record behind, and
// the store is compacted (in pair order, dropping records back at their
// initial state) at the first step that finds such orphans. Without effects,
// or with effects that claim no pair, the kernel is the one without hooks,
// bit for bit.
//
// Not modelled: damping in the bond itself (PC2004 has none; the contact
// dashpots act only where the spheres overlap).

#include "dem/bond_carrier.h"
#include "dem/bond_lanes.h"
#include "dem/effects/effect.h"
#include "dem/hertz_mindlin_law.h"
#include "dem/pair_interaction.h"
#include "dem/parallel_bond.h"

#include <cstdint>
#include <filesystem>
#include <memory>
#include <ostream>
#include <span>
#include <vector>

namespace cemdem {

class ActiveEffects;

// History of the optional effects of one pair (see above).
struct PairEffectRecord {
  MomentHistory moment;      // of the effect that adds a moment, in the frame a -> b by gid
  std::uint8_t cemented = 0; // 1: a bond was installed on the pair and broke

  bool initial() const { return !cemented && norm2(moment.m) == 0; }
};

// Gershgorin bound on the bond part of M^-1 K over the intact bonds of
// `pairs` [1/s^2]: PairState::bond indexes `store`, and `more` past its end
// (bonds held elsewhere for the sum: distributed/exchange.h).
double max_bond_stiffness_per_mass(const Particles& p, const PairList& pairs,
                                   std::span<const Bond> store, std::span<const Bond> more = {});

class BondedHertzMindlinLaw final : public PairInteraction, public BondCarrier {
public:
  std::string name() const override { return "hertz-mindlin+parallel-bond"; }
  // Bonds join grains only: a surface meets the grains' Hertz–Mindlin contact.
  std::shared_ptr<const BoundaryLaw> boundary_law() const override {
    return hertz_mindlin_boundary_law();
  }
  BondCarrier* bond_carrier() override { return this; }
  const BondCarrier* bond_carrier() const override { return this; }

  void compute(const Particles& p, const Domain& domain, const MaterialTable& materials,
               PairList& pairs, double dt, std::span<PairOutput> out,
               EnergyTally& dissipated) override;
  // Without bonds, the unbonded law's one pass; with bonds, compute() and the gather.
  void compute_and_assign(Particles& p, const Domain& domain, const MaterialTable& materials,
                          PairList& pairs, double dt, std::span<PairOutput> out,
                          EnergyTally& dissipated) override;
  // Hertz–Mindlin energy of the touching pairs plus the energy of the intact
  // bonds of the list's pairs (every intact bond has its pair in the list).
  ExactSum strain_energy(const Particles& p, const Domain& domain, const MaterialTable& materials,
                         const PairList& pairs) const override;
  // Gershgorin bound on the bond part of M^-1 K (see bonded_law.cc) [1/s^2].
  double max_stiffness_per_mass(const Particles& p, const PairList& pairs) const override {
    return max_bond_stiffness_per_mass(p, pairs, bonds_);
  }
  // The bond store (every bond with its state, in store order), the failure
  // events not yet taken, the clock, the loading state and the released energy.
  void save(StateArchive& a) const override;
  void load(const StateArchive& a) override;

  // The bond store. Use add_bond() and bond_installation.h to create bonds.
  const std::vector<Bond>& bonds() const override { return bonds_; }
  std::vector<Bond>& bonds() { return bonds_; }
  // Appends an intact, stress-free bond aligned with `n` (a -> b) and returns its
  // index; the caller sets PairState.bond of the pair to it. Throws Error on a
  // non-positive radius, stiffness or strength.
  std::int32_t add_bond(Bond b) override;
  // The same for a bond whose serial index (Bond::serial) is `serial`: a
  // distributed run's installation, which gives each rank its own bonds.
  std::int32_t add_bond(Bond b, std::uint32_t serial);
  void reserve_bonds(std::size_t more) override { bonds_.reserve(bonds_.size() + more); }
  // Index of the bond between these two particles (either order), or -1.
  std::int32_t find_bond(GlobalId a, GlobalId b) const override;

  // The loading state stored with each failure event (e.g. axial strain).
  void set_loading_state(double s) override { loading_ = s; }
  double loading_state() const override { return loading_; }

  // Step and time of the next force evaluation.
  void set_clock(std::size_t step, double time) {
    step_ = step;
    time_ = time;
    clock_set_ = true;
  }

  // Failure events since the last take_events(), in a thread-independent order.
  const std::vector<BondFailureEvent>& events() const override { return events_; }
  std::vector<BondFailureEvent> take_events() override;

  // Intact / broken-normal / broken-shear bonds of the store now (O(bonds)).
  BondCounts counts() const override;
  // Cumulative elastic energy of bonds at the moment they broke [J].
  double energy_released() const override { return released_; }
  // A distributed run (distributed/): each rank's share of the released
  // energy, or the ranks' sum and their events in a state assembled from them.
  void set_energy_released(double e) { released_ = e; }
  void append_events(std::span<const BondFailureEvent> e) {
    events_.insert(events_.end(), e.begin(), e.end());
  }

  // Pins the instruction set of both kernels (for tests and benchmarks);
  // refused if the CPU lacks it.
  void set_kernel_isa(KernelIsa isa) { contact_.set_kernel_isa(isa); }
  KernelIsa kernel_isa() const { return contact_.kernel_isa(); }
  // The bonded pairs through the scalar kernel instead of the lanes: the
  // reference the lanes must match bit for bit (tests).
  void set_scalar_reference(bool on) { scalar_reference_ = on; }

  // The active optional effects (dem/effects/registry.h), shared with the
  // bond installation; null: none.
  void set_effects(std::shared_ptr<const ActiveEffects> effects) { effects_ = std::move(effects); }
  const ActiveEffects* effects() const override { return effects_.get(); }
  // The effects' per-pair records; PairState.effect indexes them. A
  // distributed run's ranks move a record with its pair (distributed/):
  // records no pair refers to are dropped at the next force evaluation.
  const std::vector<PairEffectRecord>& effect_records() const { return records_; }
  std::vector<PairEffectRecord>& effect_records() { return records_; }

private:
  // Advances the bonds' clock and splits the pairs into bonded_ and free_;
  // false when no pair has a bond (the unbonded law then does everything).
  bool split(PairList& pairs, double dt);
  // compute() after a split() that found bonds.
  void compute_split(const Particles& p, const Domain& domain, const MaterialTable& materials,
                     PairList& pairs, double dt, std::span<PairOutput> out,
                     EnergyTally& dissipated);
  // The vectorised kernel over bonded_ (no effects).
  void compute_lanes(const Particles& p, const Domain& domain, const MaterialTable& materials,
                     PairList& pairs, double dt, std::span<PairOutput> out,
                     EnergyTally& dissipated);
  // The scalar kernel over bonded_, with the effects' hooks or without (the
  // lanes' reference).
  template <bool kEffects>
  void compute_scalar(const Particles& p, const Domain& domain, const MaterialTable& materials,
                      PairList& pairs, double dt, std::span<PairOutput> out,
                      EnergyTally& dissipated);
  // The kernels' failures as events, in pair order, and their energy released.
  void take_failures(const Domain& domain, double dt);
  bool pair_effects() const;
  // Drops the records no pair refers to any more (see above).
  void compact_records(PairList& pairs);
  // Appends the records the kernel made, in pair order.
  void add_new_records(PairList& pairs);
  // Elastic energy of the effects' moments [J].
  void add_effects_strain_energy(const PairList& pairs, ExactSum& e) const;
  void save_records(StateArchive& a) const;
  void load_records(const StateArchive& a);

  std::vector<Bond> bonds_;
  std::vector<BondFailureEvent> events_;
  std::vector<std::vector<BondFailure>> failures_; // per thread, for take_failures()
  std::vector<hertz::Constants> constants_;        // per material pair, for the lanes
  std::vector<EnergyTally> partial_;               // per chunk of the lanes
  std::shared_ptr<const ActiveEffects> effects_;
  std::vector<PairEffectRecord> records_;
  // Records made in the kernel, per thread with their pair, added after it.
  std::vector<std::vector<std::pair<std::size_t, PairEffectRecord>>> new_records_;
  HertzMindlinLaw contact_;
  // Per-step split of the pair list (kept to avoid reallocation).
  std::vector<std::uint32_t> bonded_, free_;
  double loading_ = 0;
  double released_ = 0;
  std::size_t step_ = 0;
  double time_ = 0;
  bool started_ = false;
  bool clock_set_ = false;
  bool scalar_reference_ = false;
};

} // namespace cemdem
