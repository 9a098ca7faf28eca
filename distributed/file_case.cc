#include "distributed/file_case.h"

#include "base/error.h"
#include "dem/bond_carrier.h"
#include "dem/particle_file_case.h"
#include "distributed/assemble.h"
#include "distributed/bond_installation.h"
#include "distributed/checkpoint_part.h"
#include "distributed/exchange.h"
#include "distributed/pieces.h"
#include "snapshot/hdf5_archive.h"
#include "triaxial/run_checkpoint.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>

namespace cemdem::distributed {

namespace {

constexpr const char* kBondReportEntry = "particle_file_case/bond_installation";

// DIR/checkpoint.h5 of the whole state (rank 0), in the serial form: the
// case's identity (triaxial/run_checkpoint.h), Simulation::save and the
// bond installation's report.
void write_checkpoint(const Simulation& whole, const nlohmann::json& bond_report,
                      const RunOptions& options) {
  const auto a = Hdf5Archive::create(options.output_dir / "checkpoint.h5");
  put_case_identity(*a, options.parameters, options.case_file);
  whole.save(*a);
  if (!bond_report.is_null())
    a->put_string(kBondReportEntry, bond_report.dump());
  a->commit();
}

class RankStepper final : public CaseStepper {
public:
  RankStepper(Simulation& local, Exchange& exchange, Simulation* whole, const RunOptions& options,
              const nlohmann::json& bond_report)
      : local_(local), exchange_(exchange), whole_(whole), options_(options),
        bond_report_(bond_report) {}
  void step() override {
    local_.step();
    const std::size_t now = local_.steps_done();
    if (options_.stop_after_steps == 0 || now < options_.stop_after_steps)
      return;
    whole();
    if (whole_) {
      std::filesystem::create_directories(options_.output_dir);
      write_checkpoint(*whole_, bond_report_, options_);
    }
    throw Interrupted("stopped after step " + std::to_string(now) + " with " +
                      (options_.output_dir / "checkpoint.h5").string() +
                      "; continue with --restart (on any number of ranks)");
  }
  // Assembled once per step: a row and a snapshot of one step share it.
  Simulation* whole() override {
    if (local_.steps_done() != assembled_at_) {
      assemble(local_, whole_);
      assembled_at_ = local_.steps_done();
    }
    return whole_;
  }
  int pieces() const override { return ranks(); }
  void write_pieces(const std::filesystem::path& particle_dir,
                    const std::filesystem::path& bond_dir) override {
    write_own_pieces(local_, particle_dir, bond_dir);
  }
  nlohmann::json distributed_report() override {
    return traffic_report(
        exchange_,
        {std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count()});
  }

private:
  Simulation& local_;
  Exchange& exchange_;
  Simulation* whole_;
  const RunOptions& options_;
  const nlohmann::json& bond_report_;
  std::size_t assembled_at_ = ~std::size_t{0}; // the step of the last assembly
  std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
};

// The packing cemented and initialised decomposed (collective), as
// set_up_particle_file_case does it serially: every rank has read the whole
// file (particles only) and keeps its box before any list is built; the
// bonds go on the pairs each rank computes (bond_installation.h) and the
// first forces are those of a rebuild. Rank 0's whole state, read the same
// way, takes the result assembled and its energy as the balance's
// reference. No rank builds the whole list or bond store.
void cement_and_initialise(ParameterSet& prm, ParticleFileSetup& setup, Exchange& exchange,
                           CaseStepper& stepper, Simulation* whole) {
  Simulation& local = *setup.sim;
  if (setup.bonds.install)
    setup.bond_report =
        bond_installation_json(install_case_bonds(local, exchange, whole, setup.bonds).report);
  plan_particle_file_steps(prm, setup);
  local.initialise();
  stepper.whole();
  std::string refused;
  if (whole) {
    whole->take_initial_state();
    try {
      check_initial_energy(*whole, setup.file);
    } catch (const Error& e) {
      refused = e.what();
    }
  }
  raise_everywhere(refused);
}

} // namespace

void run_particle_file_case(ParameterSet& prm, const RunOptions& options) {
  // Every rank reads and checks the case as a serial run does, its
  // particles in id order; rank 0 a second time for its whole state.
  ParticleFileSetup setup = read_particle_file_case(prm, options, true);
  std::unique_ptr<Simulation> whole;
  if (rank() == 0)
    whole = std::move(read_particle_file_case(prm, options, true).sim);
  const SimulationSettings st = parse_simulation_parameters(prm);
  Simulation& sim = *setup.sim;
  // A checkpoint holds the whole state: every rank reads its part of it
  // (load_part), whatever the number of ranks that wrote it; rank 0 the
  // whole too.
  std::unique_ptr<Exchange> exchange;
  if (!options.restart.empty()) {
    const auto a = open_checkpoint(options.restart, options.parameters, options.former_spellings,
                                   options.parameter_defaults);
    exchange = load_part(*a, sim, st);
    // The stores in the order a decomposition keeps them.
    exchange->keep_near(sim);
    if (a->contains(kBondReportEntry))
      setup.bond_report = nlohmann::json::parse(a->get_string(kBondReportEntry));
    if (whole)
      whole->load(*a);
    plan_particle_file_steps(prm, setup);
  } else {
    exchange = cut_space(sim.particles.x, sim.domain, st, ghost_width(sim));
  }
  exchange->decompose(sim);
  RankStepper stepper(sim, *exchange, whole.get(), options, setup.bond_report);
  // Bad bond options and an initial state that is not finite: one error,
  // as a serial run gives it (ErrorEverywhere), before anything is written.
  if (options.restart.empty())
    cement_and_initialise(prm, setup, *exchange, stepper, whole.get());

  try {
    run_particle_file_steps(setup, stepper, options);
  } catch (const Interrupted&) {
    throw; // on every rank at the same step
  } catch (const std::exception& e) {
    // std::fprintf: the other ranks' std::cerr is silenced (apps/main.cc).
    std::fprintf(stderr, "cemdem: error (rank %d): %s\n", rank(), e.what());
    abort_all(1);
  }
}

} // namespace cemdem::distributed
