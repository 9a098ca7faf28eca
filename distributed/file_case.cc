#include "distributed/file_case.h"

#include "dem/bond_carrier.h"
#include "dem/effects/registry.h"
#include "dem/error.h"
#include "dem/particle_file_case.h"
#include "distributed/assemble.h"
#include "distributed/exchange.h"

#include <algorithm>
#include <cstdio>

namespace cemdem::distributed {

namespace {

class RankStepper final : public CaseStepper {
public:
  RankStepper(Simulation& local, Exchange& exchange, Simulation* whole)
      : local_(local), exchange_(exchange), whole_(whole) {}
  void step() override { local_.step(); }
  Simulation* whole() override {
    assemble(local_, exchange_, whole_);
    return whole_;
  }

private:
  Simulation& local_;
  Exchange& exchange_;
  Simulation* whole_;
};

// The ghost layer: the interaction range 2 r_max + skin, and one more skin
// for bonded pairs, which stay in the list beyond it until they break [m].
double ghost_width(Simulation& sim) {
  double r_max = 0;
  for (double r : sim.particles.radius)
    r_max = std::max(r_max, r);
  return 2.0 * r_max + 2.0 * sim.neighbor_search().skin();
}

} // namespace

void run_particle_file_case(ParameterSet& prm, const RunOptions& options) {
  // Every rank sets the whole case up, as a serial run does, with the
  // particles in id order: the decomposition starts from identical states.
  ParticleFileSetup setup = set_up_particle_file_case(prm, options, true);
  if (setup.sim->pair_interaction().bond_carrier() &&
      setup.sim->pair_interaction().bond_carrier()->effects() &&
      !setup.sim->pair_interaction().bond_carrier()->effects()->empty())
    throw Error(prm.source() + ": the optional effects (subsection Effects) do not run under "
                               "mpirun yet; run this case without it");
  std::unique_ptr<ParticleFileSetup> whole;
  if (rank() == 0)
    whole = std::make_unique<ParticleFileSetup>(set_up_particle_file_case(prm, options, true));

  try {
    Simulation& sim = *setup.sim;
    Exchange exchange(Slabs(sim.particles.x, sim.domain, ranks()), ghost_width(sim));
    exchange.decompose(sim);
    RankStepper stepper(sim, exchange, whole ? whole->sim.get() : nullptr);
    run_particle_file_steps(setup, stepper, options);
  } catch (const std::exception& e) {
    // std::fprintf: the other ranks' std::cerr is silenced (apps/main.cc).
    std::fprintf(stderr, "cemdem: error (rank %d): %s\n", rank(), e.what());
    abort_all(1);
  }
}

} // namespace cemdem::distributed
