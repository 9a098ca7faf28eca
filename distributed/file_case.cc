#include "distributed/file_case.h"

#include "base/error.h"
#include "dem/bond_carrier.h"
#include "dem/particle_file_case.h"
#include "distributed/assemble.h"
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

// DIR/checkpoint.h5 of the whole state (rank 0), in the serial form: the
// case's identity (triaxial/run_checkpoint.h) and Simulation::save.
void write_checkpoint(const Simulation& whole, const RunOptions& options) {
  const auto a = Hdf5Archive::create(options.output_dir / "checkpoint.h5");
  put_case_identity(*a, options.parameters, options.case_file);
  whole.save(*a);
  a->commit();
}

class RankStepper final : public CaseStepper {
public:
  RankStepper(Simulation& local, Exchange& exchange, Simulation* whole, const RunOptions& options)
      : local_(local), exchange_(exchange), whole_(whole), options_(options) {}
  void step() override {
    local_.step();
    const std::size_t now = local_.steps_done();
    if (options_.stop_after_steps == 0 || now < options_.stop_after_steps)
      return;
    assemble(local_, whole_);
    if (whole_) {
      std::filesystem::create_directories(options_.output_dir);
      write_checkpoint(*whole_, options_);
    }
    throw Interrupted("stopped after step " + std::to_string(now) + " with " +
                      (options_.output_dir / "checkpoint.h5").string() +
                      "; continue with --restart (on any number of ranks)");
  }
  Simulation* whole() override {
    assemble(local_, whole_);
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
  std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
};

} // namespace

void run_particle_file_case(ParameterSet& prm, const RunOptions& options) {
  // Every rank sets the whole case up, as a serial run does, with the
  // particles in id order: the decomposition starts from identical states.
  ParticleFileSetup setup = set_up_particle_file_case(prm, options, true);
  std::unique_ptr<ParticleFileSetup> whole;
  if (rank() == 0)
    whole = std::make_unique<ParticleFileSetup>(set_up_particle_file_case(prm, options, true));
  // A checkpoint holds the whole state: every rank reads it, whatever the
  // number of ranks that wrote it.
  if (!options.restart.empty()) {
    const auto a = open_checkpoint(options.restart, options.parameters, options.former_spellings,
                                   options.parameter_defaults);
    setup.sim->load(*a);
    drop_loaded_events(*setup.sim);
    if (whole)
      whole->sim->load(*a);
  }

  try {
    Simulation& sim = *setup.sim;
    const SimulationSettings st = parse_simulation_parameters(prm);
    Exchange exchange(
        Decomposition(sim.particles.x, sim.domain, ranks(), cut_kind(st.decomposition)),
        ghost_width(sim), st.rebalance_threshold);
    exchange.decompose(sim);
    RankStepper stepper(sim, exchange, whole ? whole->sim.get() : nullptr, options);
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
