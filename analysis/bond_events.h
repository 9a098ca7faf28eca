#pragma once
// The bond failures of a run, from DIR/bond_events.csv (one row per failure,
// written by the triaxial output as they happen; `loading` is the axial
// strain at the failure): the broken fraction by mode over the run at the
// resolution of single events (paper Fig. 14), beside the per-snapshot counts
// from snapshots.h5.

#include "dem/vec3.h"

#include <filesystem>
#include <vector>

namespace cemdem::analysis {

struct BondEvent {
  double loading = 0; // the run's loading state at the failure (axial strain) [-]
  Vec3 position;      // [m]
  bool shear = false; // false: broken in tension (normal mode)
};

// Throws Error naming the file and line of a row that does not parse.
std::vector<BondEvent> read_bond_events(const std::filesystem::path& csv);

// OUT/breakage_history.csv (cumulative counts and fractions of `bonds` after
// each event) and its figure. False when the figure was not drawn.
bool write_breakage_history(const std::filesystem::path& out, const std::vector<BondEvent>& events,
                            std::size_t bonds);

} // namespace cemdem::analysis
