#include "triaxial/restore_point.h"

#include "base/error.h"
#include "dem/simulation.h"
#include "triaxial/triaxial_run.h"

namespace cemdem {

void RestorePoint::save() {
  archive_.clear();
  run_.sim().save(archive_);
  run_.save(archive_);
  saved_ = true;
}

void RestorePoint::restore() {
  if (!saved_)
    throw Error("restore: no state saved");
  run_.sim().load(archive_);
  run_.load(archive_);
}

} // namespace cemdem
