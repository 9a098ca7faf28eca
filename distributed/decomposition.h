#pragma once
// Which rank owns a particle, and which ranks hold it as a ghost: the space
// cut by planes into one axis-aligned box per rank.
//
// Two ways of cutting, the same tree. Every node splits its ranks into two
// halves (the lower half of an odd count the smaller) with a plane placed so
// that each side holds its share of the particles; a leaf is one rank's box.
//
// - `slabs`: every plane across the one axis where the particles spread
//   farthest at the first cut. A rank then has at most two neighbours, and
//   traffic per rank is two faces of the specimen's section whatever the
//   rank count: good while a slab is several ghost layers thick.
// - `bisection` (recursive coordinate bisection): each node cuts across the
//   axis where its own particles spread farthest, so the boxes stay near
//   cubes and a box's ghost surface shrinks with the rank count as
//   (N/P)^(2/3). Slabs of a fixed section thin out as 1/P and stop paying
//   once as thin as the ghost layer (2 r_max + 2 skin, about two grain
//   diameters): for the study's specimen (D = 1.5 H) at a million grains,
//   from about 30 ranks; a cube of 50k grains from about 16.
//
// The cuts give every box its share of the particles when they are made: at
// the start, and at a rebuild where a rank's count has grown past the mean
// by the rebalance threshold (Exchange). Which rank owns a particle changes
// no bit of the trajectory (the sums run in global id order), only the
// traffic.

#include "dem/domain.h"
#include "dem/particles.h"

#include <span>
#include <string>
#include <vector>

namespace cemdem::distributed {

enum class CutKind { slabs, bisection };

// "slabs" or "bisection"; the parameter's values.
CutKind cut_kind(const std::string& name);
std::string to_string(CutKind kind);

class Decomposition {
public:
  Decomposition() = default;
  // Cuts the space for `ranks` ranks with as many of the positions `x` in
  // each box [m].
  Decomposition(std::span<const Vec3> x, const Domain& domain, int ranks, CutKind kind);

  // New cuts, the same kind, for the positions `x` of every particle [m].
  // Slabs keep their axis.
  void recut(std::span<const Vec3> x);

  CutKind kind() const { return kind_; }
  int ranks() const { return ranks_; }
  // The planes, in the tree's order (the root first): for tests and reports.
  struct Plane {
    int axis;
    double at; // [m]; a position on it belongs to the upper side
  };
  std::vector<Plane> planes() const;

  // The box holding a position (wrapped into the box in periodic directions).
  int owner(const Vec3& x) const;
  // Appends, in increasing order, the ranks other than owner(x) whose box
  // lies within `width` of x (through the periodic box where it is periodic):
  // the ranks that hold x as a ghost [m].
  void ghost_ranks(const Vec3& x, double width, std::vector<int>& out) const;

private:
  struct Box {
    Vec3 lo, hi; // ±infinity in a direction that is neither periodic nor cut
  };
  struct Node {
    Box box;
    int first_rank = 0; // a leaf's rank
    int axis = -1;      // -1: a leaf
    double at = 0;      // the plane [m]
    int low = -1, high = -1;
  };

  // The tree for positions `x` (wrapped here); the slabs' axis too at the
  // first cut.
  void build(std::span<const Vec3> x, bool choose_slab_axis);
  int split(std::vector<std::uint32_t>& subset, std::span<const Vec3> x, const Box& box,
            int first_rank, int ranks);
  // The axis a node's particles spread farthest along (a periodic direction
  // the box spans whole counts as the box's length).
  int widest(const std::vector<std::uint32_t>& subset, std::span<const Vec3> x,
             const Box& box) const;
  double distance_squared(const Vec3& x, const Box& box) const;
  void near(int node, const Vec3& x, double width_squared, int own, std::vector<int>& out) const;

  CutKind kind_ = CutKind::slabs;
  Domain domain_;
  int ranks_ = 1;
  int slab_axis_ = 0;
  std::vector<Node> nodes_; // nodes_[0] is the root
};

} // namespace cemdem::distributed
