#pragma once
// A saved state of the triaxial system in memory, to return to it exactly:
// after a shear-wave probe the shear resumes from the state before the probe,
// bit for bit, as if the probe had not run.
//
// Saved: the particles, the materials, the loop's own state (clock, pair list
// and history, neighbour-list bookkeeping, energy tallies; Simulation::LoopState),
// the pair law's state (the bond store and its events), every boundary (walls,
// rings: position, speed, servo state, contact history, work) and the cell's
// control law. Restoring assigns into the existing objects, so references to
// the boundaries stay valid. Known pair laws: HertzMindlinLaw (stateless
// between steps) and BondedHertzMindlinLaw; known boundaries: PlaneWall and
// StackedWalls. Any other type is refused with an Error at save().

#include "coupling/stacked_walls.h"
#include "coupling/triaxial_cell.h"
#include "dem/bonded_law.h"
#include "dem/plane_wall.h"
#include "dem/simulation.h"

#include <optional>
#include <variant>
#include <vector>

namespace cemdem {

class RestorePoint {
public:
  void save(const Simulation& sim, const TriaxialCell& cell);
  // Throws Error when nothing was saved or the system changed its make-up.
  void restore(Simulation& sim, TriaxialCell& cell) const;
  bool empty() const { return !saved_; }

private:
  bool saved_ = false;
  Particles particles_;
  MaterialTable materials_;
  Domain domain_;
  Vec3 gravity_;
  Simulation::LoopState loop_;
  std::optional<BondedHertzMindlinLaw> bonded_;
  std::vector<std::variant<PlaneWall, StackedWalls>> boundaries_;
  TriaxialCell::Controls controls_;
};

} // namespace cemdem
