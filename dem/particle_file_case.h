#pragma once
// Scenario "particles from file": spheres read from a CSV file, optional
// planar walls and a periodic box, run for a given time. Writes
// DIR/history.csv (energies, wall forces, tracked particles), DIR/summary.json
// DIR/vtk/particles.pvd and DIR/final_state.csv (the last state as a particle
// file, in global id order, at full precision).

#include "base/parameters.h"
#include "dem/bond_installation.h"
#include "dem/particle_file.h"
#include "dem/run_options.h"
#include "dem/simulation.h"

#include <filesystem>
#include <memory>
#include <vector>

#include <nlohmann/json.hpp>

namespace cemdem {

void declare_particle_file_case(ParameterSet& prm);
void run_particle_file_case(ParameterSet& prm, const RunOptions& options);

// What the subsection "Particles from file" asks for.
struct FileCase {
  std::filesystem::path path; // the particle file
  double end_time = 0;        // [s]
  double output_interval = 0; // [s], 0: 200 rows
  double vtk_interval = 0;    // [s], 0: first and last state
  std::vector<GlobalId> tracked;
};

// How many steps, and every how many a history row and a snapshot (0: none
// between the first and the last).
struct StepPlan {
  double dt = 0; // [s]
  std::size_t total = 0, out_every = 1, vtk_every = 0;
};

// The case read, checked and set up to its first forces (Simulation::
// initialise), before anything is written.
struct ParticleFileSetup {
  std::unique_ptr<Simulation> sim = std::make_unique<Simulation>();
  FileCase file;
  StepPlan plan;
  BondParameters bonds;       // subsection Bonds; bonds.install: the packing is cemented
  nlohmann::json bond_report; // the installation's, for summary.json
};
// `id_order`: the particles stay in global id order ('sort interval' 0), as
// a distributed run needs them (distributed/exchange.h).
ParticleFileSetup set_up_particle_file_case(ParameterSet& prm, const RunOptions& options,
                                            bool id_order);

// The parts of set_up_particle_file_case, for a distributed run, which
// cements and initialises the packing decomposed: the case read and checked,
// with its spheres, walls, pair law and settings (no list, no bond, no
// force yet); the installation's report as summary.json gives it; the
// steps planned with the time step the bonds left; the initial state's
// energy checked (Error naming the particle file when it is not finite).
ParticleFileSetup read_particle_file_case(ParameterSet& prm, const RunOptions& options,
                                          bool id_order);
nlohmann::json bond_installation_json(const BondInstallationReport& r);
void plan_particle_file_steps(ParameterSet& prm, ParticleFileSetup& setup);
void check_initial_energy(const Simulation& sim, const FileCase& fc);

// What run_particle_file_steps() drives: the serial simulation, or one rank
// of a distributed run.
class CaseStepper {
public:
  virtual ~CaseStepper() = default;
  virtual void step() = 0;
  // The whole state now, to check and write out: the simulation, or on rank
  // 0 of a distributed run the state assembled from every rank (null on the
  // others; a collective call there).
  virtual Simulation* whole() = 0;
  // What summary.json adds under "distributed" (null: nothing); collective.
  virtual nlohmann::json distributed_report() { return nullptr; }
  // A distributed run's ParaView snapshots in pieces (dem/grain_series.h):
  // the ranks, each writing one (0: the whole files of a serial run), and
  // the collective write of the pieces (GrainSeries::PieceWriter), which
  // the ranks where whole() is null call where rank 0 writes a snapshot.
  virtual int pieces() const { return 0; }
  virtual void write_pieces(const std::filesystem::path& /*particle_dir*/,
                            const std::filesystem::path& /*bond_dir*/) {}
};
// Runs the plan: history.csv, bond events and snapshots as it goes, then
// summary.json, all written from whole() (nothing where it is null).
void run_particle_file_steps(const ParticleFileSetup& setup, CaseStepper& stepper,
                             const RunOptions& options);

} // namespace cemdem
