#pragma once
// The FE sleeve as the particles see it: its deformed cells as flat triangles,
// and a broad phase that finds, for a sphere, the triangles it may touch.
//
// Facets. Each bilinear cell (nodes 0 = (i, j), 1 = (i+1, j), 2 = (i, j+1),
// 3 = (i+1, j+1), fem_membrane/membrane.h) is split along its 0-3 diagonal
// into (0, 1, 3) and (0, 3, 2). Both keep the cell's orientation
// (x_xi cross x_eta). We chose two triangles over the exact bilinear patch
// because the closest point on a triangle is found exactly and without
// iteration, its barycentric coordinates are the linear shape functions that
// distribute a contact force to the three nodes with force and moment
// balanced to round-off, and the facet is the chord of the patch: on cells of
// the order of a grain the difference to the bilinear surface (its warp) is a
// small fraction of a contact overlap.
//
// Broad phase. A uniform grid, rebuilt every step from the current node
// positions: every facet is entered in each cell its bounding box, grown by
// the largest particle radius, overlaps. Any facet within one radius of a
// particle centre then lists in the grid cell that holds the centre, so one
// cell is all a particle has to look at.

#include "dem/boundary.h"
#include "dem/particles.h"
#include "dem/vec3.h"

#include <algorithm>
#include <array>
#include <cstdint>
#include <vector>

namespace cemdem {

struct Facet {
  std::array<std::uint32_t, 3> node;
};

// Closest point of a triangle to a point: the point c = sum_i w_i x_i with
// barycentric weights w (all >= 0, summing to 1).
struct ClosestPoint {
  Vec3 point;
  std::array<double, 3> w;
  double distance2;
};
// By the Voronoi regions of the triangle's vertices, edges and face, in the
// order that needs the fewest dot products (Ericson, Real-Time Collision
// Detection, 5.1.5). Degenerate (zero-area) triangles fall into a vertex or
// edge region, never divide by zero. Inline: it runs for every candidate
// facet of every grain near the sleeve, every step.
inline ClosestPoint closest_point_on_triangle(const Vec3& p, const Vec3& a, const Vec3& b,
                                              const Vec3& c) {
  auto result = [&](double wa, double wb, double wc) {
    const Vec3 q = wa * a + wb * b + wc * c;
    return ClosestPoint{q, {wa, wb, wc}, norm2(p - q)};
  };
  const Vec3 ab = b - a, ac = c - a, ap = p - a;
  const double d1 = dot(ab, ap), d2 = dot(ac, ap);
  if (d1 <= 0 && d2 <= 0)
    return result(1, 0, 0);
  const Vec3 bp = p - b;
  const double d3 = dot(ab, bp), d4 = dot(ac, bp);
  if (d3 >= 0 && d4 <= d3)
    return result(0, 1, 0);
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) {
    const double v = d1 / (d1 - d3);
    return result(1 - v, v, 0);
  }
  const Vec3 cp = p - c;
  const double d5 = dot(ab, cp), d6 = dot(ac, cp);
  if (d6 >= 0 && d5 <= d6)
    return result(0, 0, 1);
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) {
    const double w = d2 / (d2 - d6);
    return result(1 - w, 0, w);
  }
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0) {
    const double w = (d4 - d3) / ((d4 - d3) + (d5 - d6));
    return result(0, 1 - w, w);
  }
  const double denom = 1.0 / (va + vb + vc);
  const double v = vb * denom, w = vc * denom;
  return result(1 - v - w, v, w);
}

// Two triangles per cell, from the cells' four node indices.
std::vector<Facet> split_cells(const std::vector<std::array<unsigned int, 4>>& cells);

class FacetGrid {
public:
  // Rebuilds the grid over the facets at the node positions `x`, for
  // particles of radius at most `reach` [m].
  void build(const std::vector<Facet>& facets, const std::vector<std::array<double, 3>>& x,
             double reach);
  // The facets that may lie within `reach` of the point, in increasing index.
  // Empty outside the grid.
  std::pair<const std::uint32_t*, const std::uint32_t*> candidates(const Vec3& point) const;
  // Squared distance from a point to facet f's bounding box (0 inside) [m^2]:
  // a lower bound of its distance to the facet, for cheap rejection.
  double box_distance2(std::uint32_t f, const Vec3& point) const {
    const Vec3 &lo = box_[f][0], &hi = box_[f][1];
    const double dx = std::max({lo.x - point.x, 0.0, point.x - hi.x});
    const double dy = std::max({lo.y - point.y, 0.0, point.y - hi.y});
    const double dz = std::max({lo.z - point.z, 0.0, point.z - hi.z});
    return dx * dx + dy * dy + dz * dz;
  }

private:
  Vec3 origin_;
  double inv_cell_ = 0;
  std::array<long, 3> dims_{0, 0, 0};
  std::vector<std::uint32_t> start_, items_;
  std::vector<std::array<Vec3, 2>> box_;   // bounding box per facet
  std::vector<std::array<long, 6>> range_; // scratch: cell box per facet
};

// The facets each particle may touch: a Verlet list over the deforming sleeve.
// A pair enters when the particle is within its radius plus `skin` of the
// facet. A facet point moves no more than the farthest node does, so the list
// holds every touching pair until the particles' approach (motion plus radius
// growth) plus the largest node displacement since the build exceed the
// skin; then, or when the particles were re-sorted, added or removed, it is
// rebuilt. The particles' approach comes from the neighbor search's drift
// when the step loop gives it (the particles' own sweep, 4 arrays of every
// particle each step, was most of this list's cost); without it, from
// comparing every particle with its state at the build.
class FacetNeighbors {
public:
  void update(const std::vector<Facet>& facets, const std::vector<std::array<double, 3>>& x,
              const Particles& p, double skin, const ParticleDrift* drift = nullptr);
  // Candidate facets of particle k, in increasing index (none for a ghost).
  std::pair<const std::uint32_t*, const std::uint32_t*> of(std::size_t k) const {
    return {items_.data() + start_[k], items_.data() + start_[k + 1]};
  }
  void prefetch(std::size_t k) const { __builtin_prefetch(&start_[k]); }
  // The particles with at least one candidate, in increasing index.
  const std::vector<std::uint32_t>& near() const { return near_; }
  std::size_t builds() const { return builds_; }

private:
  bool stale(const std::vector<std::array<double, 3>>& x, const Particles& p, double skin,
             const ParticleDrift* drift) const;

  FacetGrid grid_;
  std::vector<std::uint32_t> start_{0}, items_, near_;
  std::vector<std::vector<std::uint32_t>> chunks_ = std::vector<std::vector<std::uint32_t>>(64);
  std::vector<GlobalId> ids_;
  std::vector<std::uint8_t> ghosts_;
  std::vector<Vec3> x_particles_;
  std::vector<double> radii_;
  std::vector<std::array<double, 3>> x_nodes_;
  DriftMark mark_;
  std::size_t builds_ = 0;
};

} // namespace cemdem
