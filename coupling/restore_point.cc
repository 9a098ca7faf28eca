#include "coupling/restore_point.h"

#include "dem/error.h"
#include "dem/hertz_mindlin_law.h"

namespace cemdem {

void RestorePoint::save(const Simulation& sim, const TriaxialCell& cell) {
  const PairInteraction& law = sim.pair_interaction();
  bonded_.reset();
  if (const auto* b = dynamic_cast<const BondedHertzMindlinLaw*>(&law))
    bonded_ = *b;
  else if (!dynamic_cast<const HertzMindlinLaw*>(&law))
    throw Error("cannot save the state of pair law '" + law.name() + "'");
  boundaries_.clear();
  for (const auto& b : sim.boundaries()) {
    if (const auto* w = dynamic_cast<const PlaneWall*>(b.get()))
      boundaries_.emplace_back(*w);
    else if (const auto* r = dynamic_cast<const StackedWalls*>(b.get()))
      boundaries_.emplace_back(*r);
    else
      throw Error("cannot save the state of boundary '" + b->name() + "'");
  }
  particles_ = sim.particles;
  materials_ = sim.materials;
  domain_ = sim.domain;
  gravity_ = sim.gravity;
  loop_ = sim.loop_state();
  controls_ = cell.controls();
  saved_ = true;
}

void RestorePoint::restore(Simulation& sim, TriaxialCell& cell) const {
  if (!saved_)
    throw Error("restore: no state saved");
  if (sim.boundaries().size() != boundaries_.size())
    throw Error("restore: the boundaries changed since the state was saved");
  for (std::size_t k = 0; k < boundaries_.size(); ++k) {
    Boundary* b = sim.boundaries()[k].get();
    if (const auto* w = std::get_if<PlaneWall>(&boundaries_[k])) {
      auto* target = dynamic_cast<PlaneWall*>(b);
      if (!target)
        throw Error("restore: boundary " + std::to_string(k) + " changed type");
      *target = *w;
    } else {
      auto* target = dynamic_cast<StackedWalls*>(b);
      if (!target)
        throw Error("restore: boundary " + std::to_string(k) + " changed type");
      *target = std::get<StackedWalls>(boundaries_[k]);
    }
  }
  if (bonded_) {
    auto* b = dynamic_cast<BondedHertzMindlinLaw*>(&sim.pair_interaction());
    if (!b)
      throw Error("restore: the pair law changed since the state was saved");
    *b = *bonded_;
  }
  sim.particles = particles_;
  sim.materials = materials_;
  sim.domain = domain_;
  sim.gravity = gravity_;
  sim.set_loop_state(loop_);
  cell.set_controls(controls_);
}

} // namespace cemdem
