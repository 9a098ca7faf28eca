#pragma once
// A shear-wave probe under mpirun (triaxial/probe_system.h): every rank
// steps its part; the probe's grains are sampled where they are owned and
// handed to every rank; the whole state is rank 0's, assembled on demand;
// a state to return to is each rank's part with its exchange, and rank 0's
// whole state beside it.

#include "distributed/exchange.h"
#include "triaxial/probe_system.h"
#include "triaxial/restore_point.h"

#include <functional>
#include <memory>

namespace cemdem {
class TriaxialRun;
}

namespace cemdem::distributed {

class DistributedProbeSystem final : public ProbeSystem {
public:
  // `whole`: assembles the whole state and returns it on rank 0, null
  // elsewhere (collective).
  DistributedProbeSystem(Simulation& local, std::function<const Simulation*()> whole)
      : local_(local), whole_(std::move(whole)) {}
  Simulation& sim() override { return local_; }
  const Simulation* whole() override { return whole_(); }
  void share(std::vector<double>& values) override;
  void share(std::vector<GlobalId>& values) override;
  // One all-gather of the owned grains' samples.
  std::vector<GrainSample> sample(LocalGrains& g) override;

private:
  Simulation& local_;
  std::function<const Simulation*()> whole_;
};

// The local part (particles with their ghost flags, pairs, the rank's own
// bonds with their serial indices, boundaries, cell control) and the
// exchange that matches it; on rank 0 also the whole state, whose bond
// store and failure events are more than an assembly remakes. What the
// ranks sent in between stays counted (Traffic).
class PartRestorePoint final : public StatePoint {
public:
  // `whole`: rank 0's (null elsewhere).
  PartRestorePoint(TriaxialRun& local, std::unique_ptr<Exchange>& exchange, TriaxialRun* whole);
  void save() override;
  void restore() override;

private:
  RestorePoint local_;
  std::unique_ptr<Exchange>& exchange_;
  std::unique_ptr<Exchange> saved_;
  std::unique_ptr<RestorePoint> whole_;
};

} // namespace cemdem::distributed
