#pragma once
// One DEM system and the one time-stepping loop that serves every stage.
//
// A step: half kick, drift, move the boundaries, (re)build the neighbor list
// when due, pair forces, boundary forces, body forces, half kick. This is
// velocity Verlet for the translations and the same half-step scheme for the
// spins of the spheres (spheres need no orientation to be integrated).

#include "dem/boundary.h"
#include "dem/domain.h"
#include "dem/material.h"
#include "dem/neighbor_search.h"
#include "dem/pair_interaction.h"
#include "dem/particles.h"

#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace cemdem {

struct EnergySums {
  ExactSum kinetic_translational, kinetic_rotational, strain_pairs, strain_boundaries; // [J]

  // As words for a reduction (dem/exact_sum.h), and back from `at` on.
  void append_words(std::vector<std::int64_t>& w) const;
  static EnergySums read_words(const std::vector<std::int64_t>& w, std::size_t& at);
};

struct EnergyBalance {
  double kinetic_translational = 0; // [J]
  double kinetic_rotational = 0;    // [J]
  double strain_pairs = 0;          // elastic energy in particle contacts [J]
  double strain_boundaries = 0;     // elastic energy in boundary contacts [J]
  double dissipated_damping = 0;    // cumulative, dashpots [J]
  double dissipated_friction = 0;   // cumulative, Coulomb slip [J]
  double released_bonds = 0;        // cumulative, strain energy of bonds when they broke [J]
  double work_boundaries = 0;       // cumulative work of boundaries on particles [J]
  double work_gravity = 0;          // cumulative work of gravity [J]
  double initial = 0;               // kinetic + strain at the start [J]

  double total() const {
    return kinetic_translational + kinetic_rotational + strain_pairs + strain_boundaries +
           dissipated_damping + dissipated_friction + released_bonds;
  }
  // Energy created (>0) or lost (<0) by the numerics since the start [J].
  double error() const { return total() - initial - work_boundaries - work_gravity; }
};

class Simulation;

// The part of a step a distributed run (distributed/) does differently: the
// ghosts refreshed after the drift, the rebuild decided over every rank, the
// rebuild with the particles' migration, and the pair forces with the pairs
// other ranks computed. Without one the step is the serial one.
class StepExchange {
public:
  virtual ~StepExchange() = default;
  virtual void after_drift(Simulation& sim) = 0;
  // Whether any rank's list is due, given this rank's answer.
  virtual bool rebuild_due(bool here) = 0;
  virtual void rebuild(Simulation& sim) = 0;
  // Sets `out` to this rank's pair outputs, p.f and p.t to the pair sums, and
  // adds the pairs' dissipation over the step dt [s].
  virtual void pair_forces(Simulation& sim, std::vector<PairOutput>& out, EnergyTally& dissipated,
                           double dt) = 0;
  // After the boundaries' add_forces: their sums over every rank's contacts
  // (Boundary::take_shares).
  virtual void boundary_sums(Simulation& sim) = 0;
};

// The cumulative tallies the step adds to, which a distributed run splits
// over its ranks and sums for output and checkpoints.
struct StepTallies {
  EnergyTally dissipated;  // [J]
  double work_gravity = 0; // [J]
};

// A particle that made a state unusable: its id, and a message with the
// step, where it is, and the likely cause.
struct Instability {
  GlobalId id;
  std::string message;
};

// The balance of the state's sums `s`, the tallies `t` and the bonds'
// released energy since the start, the boundaries' work and the reference.
EnergyBalance energy_balance(const EnergySums& s, const StepTallies& t, double released_bonds,
                             double work_boundaries, double initial);

class Simulation {
public:
  Simulation();

  Particles particles;
  MaterialTable materials;
  Domain domain;
  Vec3 gravity{0, 0, 0}; // [m/s^2]

  // The pair law; its boundary form goes to every boundary, now and as they
  // are added (a law without one is refused once there are boundaries).
  void set_pair_interaction(std::unique_ptr<PairInteraction> law);
  PairInteraction& pair_interaction() { return *law_; }
  const PairInteraction& pair_interaction() const { return *law_; }
  Boundary& add_boundary(std::unique_ptr<Boundary> b);
  std::vector<std::unique_ptr<Boundary>>& boundaries() { return boundaries_; }
  const std::vector<std::unique_ptr<Boundary>>& boundaries() const { return boundaries_; }

  NeighborSearch& neighbor_search() { return search_; }
  const NeighborSearch& neighbor_search() const { return search_; }
  const PairList& pairs() const { return pairs_; }
  PairList& pairs() { return pairs_; }

  // The Rayleigh time step pi R sqrt(rho/G)/(0.1631 nu + 0.8766), minimum over
  // the particles, with rho the (possibly scaled) inertial density [s].
  double rayleigh_time_step() const;
  // Largest step the system accepts: the Rayleigh step, or less when a law
  // (e.g. stiff bonds) needs it [s].
  double stable_time_step() const;
  // The same from its parts: the Rayleigh step [s] and the largest stiffness
  // per mass a law reports (PairInteraction::max_stiffness_per_mass) [1/s^2].
  static double stable_time_step(double rayleigh_step, double stiffness_per_mass);
  // Sets the time step; refuses one above the stable limit.
  void set_time_step(double dt);
  double time_step() const { return dt_; }

  // Multiplies every particle's mass and inertia by `factor` relative to the
  // true density (1 = no scaling). Quasi-static stages only. The kinetic
  // energy this changes without any work done goes into the energy balance's
  // reference, so that its error stays what the numerics did.
  void set_density_scaling(double factor);
  double density_scaling() const { return density_scaling_; }

  // Forces of the initial state, energy reference; call once before stepping.
  // A rank's part of a distributed run builds its list through the exchange,
  // as at a rebuild.
  void initialise();
  // What initialise() ends with: the present state's energy becomes the
  // balance's reference and the state counts as initialised. For rank 0's
  // whole state of a distributed run, whose initial forces the ranks made
  // (distributed/assemble.h).
  void take_initial_state();
  void step();
  void run(std::size_t steps) {
    for (std::size_t s = 0; s < steps; ++s)
      step();
  }

  double time() const { return time_; }
  std::size_t steps_done() const { return step_; }
  std::size_t neighbor_builds() const { return search_.builds(); }

  // Number of touching particle pairs now.
  std::size_t contacts() const;
  EnergyBalance energy() const;
  // The sums of energy() over the grains and pairs, exact: this state's
  // share when it is a rank's part (its owned grains, the pairs it computes,
  // its boundary contacts), added up over the parts through their words.
  EnergySums energy_sums() const;
  // energy() from sums already taken of this state.
  EnergyBalance energy_of(const EnergySums& s) const;
  // Work done on the particles by the boundaries since the start [J].
  double work_boundaries() const;
  // The energy balance's reference, kinetic + strain at the start [J].
  double energy_initial() const { return energy_initial_; }
  // Takes the present state as the energy balance's reference: error() is 0
  // now and from here on counts what the numerics create or lose. For changes
  // made by hand that no force did, such as grains grown into place and
  // stopped (triaxial/specimen.cc); the tallies go on accumulating.
  void rebase_energy();

  // The distributed part of the step (null: serial); not owned.
  void set_exchange(StepExchange* e) { exchange_ = e; }
  StepTallies tallies() const { return {dissipated_, work_gravity_}; }
  void set_tallies(const StepTallies& t) {
    dissipated_ = t.dissipated;
    work_gravity_ = t.work_gravity;
  }
  // Sets the clock and the pair outputs: a state assembled from a
  // distributed run's ranks (distributed/).
  void set_clock(double time, std::size_t steps_done) {
    time_ = time;
    step_ = steps_done;
  }
  void set_pair_output(std::vector<PairOutput> out) { out_ = std::move(out); }

  // The first particle whose position, velocity or spin is not finite.
  std::optional<Instability> first_non_finite() const;
  // Throws first_non_finite()'s message as an Error.
  void check_finite() const;

  // Per-pair output of the last force evaluation (force on j, torques).
  std::span<const PairOutput> pair_output() const { return out_; }

  // The whole dynamic state: particles (every attribute, in their current
  // order), clock, time step, density scaling, gravity, domain, energy
  // tallies, neighbor search, pair list with its history and last output,
  // the pair law's own state and every boundary's (boundaries/<k>/). load()
  // restores it into a Simulation set up the same way (same materials, law
  // and boundaries, in the same order), after which step() continues exactly
  // as the saved run would have: the same bits for any number of threads.
  void save(StateArchive& a) const;
  void load(const StateArchive& a);

private:
  static void give_contact_law(const PairInteraction& law, Boundary& b);
  void compute_forces();

  std::unique_ptr<PairInteraction> law_;
  std::vector<std::unique_ptr<Boundary>> boundaries_;
  StepExchange* exchange_ = nullptr;
  NeighborSearch search_;
  PairList pairs_;
  std::vector<PairOutput> out_;
  double dt_ = 0;
  double time_ = 0;
  std::size_t step_ = 0;
  double density_scaling_ = 1;
  EnergyTally dissipated_;
  double work_gravity_ = 0;
  double energy_initial_ = 0;
  bool initialised_ = false;
};

} // namespace cemdem

namespace cemdem {
class ParameterSet;

// The Rayleigh time step of one sphere, pi R sqrt(rho/G)/(0.1631 nu + 0.8766) [s].
double rayleigh_time_step(double radius, double density, const Material& m);

// Subsections "Integration", "Neighbor search" and "Domain".
struct SimulationSettings {
  double time_step = 0; // 0: safety x stable step
  double safety = 0.2;
  double density_scaling = 1;
  Vec3 gravity;
  double skin = 0; // 0: 0.2 x smallest radius
  int sort_interval = 20;
  double rebalance_threshold = 1.2;        // max / mean particles per rank (distributed/) [-]
  std::string decomposition = "bisection"; // "bisection" or "slabs" (distributed/)
  Domain domain;
};
void declare_simulation_parameters(ParameterSet& prm);
SimulationSettings parse_simulation_parameters(ParameterSet& prm);
// Applies the settings to `sim`, whose particles must exist when the time step
// is applied (it is checked against the stable limit; errors name `prm`'s
// parameters).
void apply_simulation_settings(const SimulationSettings& s, Simulation& sim, ParameterSet& prm,
                               bool with_time_step = true);
// Sets the time step of the settings (explicit or safety x stable step).
void apply_time_step(const SimulationSettings& s, Simulation& sim, ParameterSet& prm);
} // namespace cemdem
