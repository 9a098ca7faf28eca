#pragma once
// Verlet list with a skin, built on a uniform cell grid.
//
// A pair enters the list when its surfaces are closer than the skin. The list
// stays valid until some particle has moved, or grown, more than half the
// skin since the build: until then no pair outside the list can have come
// into contact. At a rebuild
// the particles may be re-sorted along the grid for memory locality, and the
// pair history is carried over by the global ids of the two particles.

#include "dem/boundary.h"
#include "dem/domain.h"
#include "dem/pair_list.h"
#include "dem/particles.h"
#include "dem/state_archive.h"

#include <cstddef>
#include <vector>

namespace cemdem {

class NeighborSearch {
public:
  explicit NeighborSearch(double skin = 0.0, int sort_every = 20)
      : skin_(skin), sort_every_(sort_every) {}

  double skin() const { return skin_; }
  void set_skin(double s) { skin_ = s; }
  void set_sort_interval(int rebuilds) { sort_every_ = rebuilds; }
  int sort_interval() const { return sort_every_; }

  // Forces a rebuild at the next step (e.g. after the radii changed).
  void invalidate() { forced_ = true; }
  // The next build puts the particles in increasing id order, whatever the
  // sort interval: the order a distributed run keeps on its ranks, for a
  // state a serial run sorted along its grid (distributed/id_order.h).
  void sort_by_id_at_next_build() { by_id_ = true; }
  // The radii grew by up to dr since the last call [m]: growth closes gaps
  // like motion, so it counts against the skin and goes into drift().
  void note_growth(double dr) { grown_ += dr; }

  // True when the list may have missed a contact: some particle may have come
  // half the skin closer to another (its displacement plus its growth since
  // the build; two of them close a gap by twice that). Also measures how far
  // the particles are from their positions at the build, for drift().
  bool needs_rebuild(const Particles& p);
  // The particles' motion as the last needs_rebuild() or build() left it
  // (dem/boundary.h): what lets the boundaries keep lists of their own.
  ParticleDrift drift() const {
    return {epoch_, travelled_ + displacement_, displacement_, grown_};
  }

  // Rebuilds `pairs`, keeping the history of pairs that persist. Wraps
  // positions into the periodic box and, every `sort_every` rebuilds, reorders
  // the particles along the cell grid. Returns true when particles were reordered.
  bool build(Particles& p, const Domain& domain, PairList& pairs);

  std::size_t builds() const { return builds_; }

  // The positions at the last build and the build count, for a state
  // assembled from a distributed run's ranks (distributed/); a set starts a
  // new epoch.
  const std::vector<Vec3>& positions_at_build() const { return x_at_build_; }
  void set_positions_at_build(std::vector<Vec3> x, std::size_t builds) {
    x_at_build_ = std::move(x);
    builds_ = builds;
    new_epoch();
  }

  // Skin, sort interval, rebuild count (it decides when the next sort is due)
  // and the positions of the last build and a pending invalidation (when the
  // next rebuild is due). A load starts a new epoch of the drift.
  void save(StateArchive& a) const;
  void load(const StateArchive& a);

private:
  void sort_particles(Particles& p, const std::vector<std::size_t>& cell_of);
  void sort_particles_by_id(Particles& p);
  void new_epoch();

  double skin_;
  int sort_every_;
  std::size_t builds_ = 0;
  std::vector<Vec3> x_at_build_;
  bool forced_ = false;
  bool by_id_ = false; // sort_by_id_at_next_build()
  // drift(): builds since the epoch began add their displacement to
  // travelled_; 0 is no epoch yet (the first build starts one).
  std::uint64_t epoch_ = 0;
  double travelled_ = 0, displacement_ = 0, grown_ = 0;
  double grown_at_build_ = 0; // grown_ at the last build [m]
};

// Every pair closer than `skin`, by brute force: the reference the grid search is
// tested against.
// The pair list with its history, in its exact order (the force sums depend on it).
void save_pair_list(StateArchive& a, const PairList& pairs);
void load_pair_list(const StateArchive& a, PairList& pairs);

// Sets begin, tbegin, tpair and the touching flags of a list whose i and j
// (i < j) are set and ordered by i, then j, over n particles.
void index_pairs(std::size_t n, PairList& pairs);

std::vector<std::pair<GlobalId, GlobalId>> brute_force_pairs(const Particles& p,
                                                             const Domain& domain, double skin);

} // namespace cemdem
