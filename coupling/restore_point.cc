#include "coupling/restore_point.h"

#include "coupling/triaxial_cell.h"
#include "dem/error.h"
#include "dem/simulation.h"

namespace cemdem {

void RestorePoint::save(const Simulation& sim, const TriaxialCell& cell) {
  archive_.clear();
  sim.save(archive_);
  cell.save(archive_);
  saved_ = true;
}

void RestorePoint::restore(Simulation& sim, TriaxialCell& cell) const {
  if (!saved_)
    throw Error("restore: no state saved");
  sim.load(archive_);
  cell.load(archive_);
}

} // namespace cemdem
