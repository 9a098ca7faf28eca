#pragma once
// A saved state of the triaxial system in memory, to return to it exactly:
// after a shear-wave probe the shear resumes from the state before the probe,
// bit for bit, as if the probe had not run.
//
// The state is the one a checkpoint holds (Simulation::save: particles, clock,
// pair list and history, neighbor search, the pair law's bond store, every
// boundary; TriaxialRun::save: the cell's control law and the strain gauges), kept in a
// MemoryArchive. Restoring loads it into the same objects, so references to the boundaries stay
// valid. A distributed run keeps each rank's part and its exchange
// (distributed/probe_system.h).

#include "dem/state_archive.h"

namespace cemdem {

class TriaxialRun;

// A state to return to.
class StatePoint {
public:
  virtual ~StatePoint() = default;
  virtual void save() = 0;
  // Throws Error when nothing was saved.
  virtual void restore() = 0;
};

class RestorePoint final : public StatePoint {
public:
  explicit RestorePoint(TriaxialRun& run) : run_(run) {}
  void save() override;
  void restore() override;

private:
  TriaxialRun& run_;
  MemoryArchive archive_;
  bool saved_ = false;
};

} // namespace cemdem
